#pragma once
// Writing a config struct as commented YAML (to_yaml) and as a markdown table
// (describe). Scalar formatting and quoting are in src/config_format.cpp.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cooperrisk/core/detail/config_traits.hpp"

namespace cooperrisk::config::detail {

[[nodiscard]] std::string format_double(double value);
[[nodiscard]] std::string format_float(float value);
/// Plain when that reads back as the same string in YAML, double-quoted otherwise.
[[nodiscard]] std::string format_string(std::string_view value);
/// Appends `text` as `#` comment lines indented by `indent` spaces.
void append_comment(std::string& out, std::size_t indent, std::string_view text);
/// Throws ConfigError: an enum value that enum_names() does not list.
[[noreturn]] void fail_unnamed_enum(long long value);

struct DescribeRow {
  std::string key;
  std::string type;
  std::string default_value;  // YAML flow text, "" for mappings
  std::string help;
  bool required = false;
};
[[nodiscard]] std::string render_markdown(const std::vector<DescribeRow>& rows);

/// A field value on one line, in YAML flow syntax.
template <class F>
std::string flow(const F& value) {
  if constexpr (std::is_same_v<F, bool>) {
    return value ? "true" : "false";
  } else if constexpr (Integer<F>) {
    return std::to_string(value);
  } else if constexpr (std::is_same_v<F, double>) {
    return format_double(value);
  } else if constexpr (std::is_same_v<F, float>) {
    return format_float(value);
  } else if constexpr (std::is_same_v<F, std::string>) {
    return format_string(value);
  } else if constexpr (NamedEnum<F>) {
    for (const auto& [enumerator, name] : enum_names(F{})) {
      if (enumerator == value) {
        return format_string(name);
      }
    }
    fail_unnamed_enum(static_cast<long long>(value));
  } else if constexpr (kIsOptional<F>) {
    return value ? flow(*value) : std::string("null");
  } else if constexpr (kIsVector<F> && !VectorOfStructs<F>) {
    std::string text = "[";
    for (const auto& item : value) {
      if (text.size() > 1) {
        text += ", ";
      }
      text += flow(item);
    }
    return text + "]";
  } else {
    static_assert(kDependentFalse<F>, "config writer: mappings only as fields or list items");
  }
}

template <ConfigStruct S>
std::string write_block(const S& value, std::size_t indent, bool comments);

/// Writes `key: value` lines, each after its help text as a comment.
class Writer {
 public:
  Writer(std::string& out, std::size_t indent, bool comments)
      : out_(out), indent_(indent), comments_(comments) {}
  template <class F>
  void operator()(std::string_view key, const F& field, std::string_view help) {
    write(key, field, help, false);
  }
  template <class F>
  void required(std::string_view key, const F& field, std::string_view help) {
    write(key, field, help, true);
  }

 private:
  template <class F>
  void write(std::string_view key, const F& field, std::string_view help, bool required) {
    if (comments_ && required) {
      append_comment(out_, indent_,
                     help.empty() ? "[required]" : "[required] " + std::string(help));
    } else if (comments_ && !help.empty()) {
      append_comment(out_, indent_, help);
    }
    out_.append(indent_, ' ').append(key).append(":");
    if constexpr (ConfigStruct<F>) {
      append_block(field);
    } else if constexpr (OptionalStruct<F>) {
      if (field) {
        append_block(*field);
      } else {
        out_ += " null\n";
      }
    } else if constexpr (VectorOfStructs<F>) {
      append_list(field);
    } else {
      out_.append(" ").append(flow(field)).append("\n");
    }
  }
  template <class S>
  void append_block(const S& value) {
    const std::string body = write_block(value, indent_ + 2, comments_);
    out_ += body.empty() ? " {}\n" : "\n" + body;
  }
  template <class V>
  void append_list(const V& list) {
    if (list.empty()) {
      out_ += " []\n";
      return;
    }
    out_ += "\n";
    const std::string dash = std::string(indent_ + 2, ' ') + "- ";
    for (std::size_t i = 0; i < list.size(); ++i) {
      // Comments on the first item only: they are the same for every item.
      std::string body = write_block(list[i], indent_ + 4, comments_ && i == 0);
      if (body.empty()) {
        body = dash + "{}\n";
      } else {
        body.replace(0, dash.size(), dash);
      }
      out_ += body;
    }
  }

  std::string& out_;
  std::size_t indent_;
  bool comments_;
};

template <ConfigStruct S>
std::string write_block(const S& value, std::size_t indent, bool comments) {
  S copy = value;  // visit_config is a non-const member; the writer only reads
  std::string out;
  Writer writer(out, indent, comments);
  copy.visit_config(writer);
  return out;
}

/// Collects one table row per key, nested keys as `link.latency_s` and the keys of
/// list items as `processes[].role`.
class Describer {
 public:
  Describer(std::vector<DescribeRow>& rows, std::string prefix)
      : rows_(rows), prefix_(std::move(prefix)) {}
  template <class F>
  void operator()(std::string_view key, const F& field, std::string_view help) {
    add(key, field, help, false);
  }
  template <class F>
  void required(std::string_view key, const F& field, std::string_view help) {
    add(key, field, help, true);
  }

 private:
  template <class F>
  void add(std::string_view key, const F& field, std::string_view help, bool required) {
    const std::string path = prefix_ + std::string(key);
    DescribeRow row{path, type_label<F>(), "", std::string(help), required};
    if constexpr (ConfigStruct<F>) {
      rows_.push_back(std::move(row));
      nested(field, path + ".");
    } else if constexpr (OptionalStruct<F>) {
      row.default_value = field ? "" : "null";
      rows_.push_back(std::move(row));
      nested(field ? *field : typename F::value_type{}, path + ".");
    } else if constexpr (VectorOfStructs<F>) {
      row.default_value = field.empty() ? "[]" : std::to_string(field.size()) + " items";
      rows_.push_back(std::move(row));
      nested(typename F::value_type{}, path + "[].");
    } else {
      row.default_value = flow(field);
      rows_.push_back(std::move(row));
    }
  }
  template <class S>
  void nested(const S& value, std::string prefix) {
    S copy = value;
    Describer describer(rows_, std::move(prefix));
    copy.visit_config(describer);
  }

  std::vector<DescribeRow>& rows_;
  std::string prefix_;
};

}  // namespace cooperrisk::config::detail
