// Scalar text for to_yaml() and describe(). Output must read back through the
// loader to the same value: doubles in shortest round-trip form, strings quoted
// whenever YAML could take them for something else.

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "cooperrisk/core/config_error.hpp"
#include "cooperrisk/core/detail/config_writer.hpp"

namespace cooperrisk::config::detail {
namespace {

template <class T>
std::string format_floating(T value) {
  if (std::isnan(value)) {
    return ".nan";
  }
  if (std::isinf(value)) {
    return value > 0 ? ".inf" : "-.inf";
  }
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  std::string text(buffer.data(), result.ptr);
  // "1" would read back fine, but "1.0" tells the reader it is a real number.
  if (text.find_first_of(".e") == std::string::npos) {
    text += ".0";
  }
  return text;
}

// Plain scalars that YAML (1.1 or 1.2) or our loader would not read as a string.
bool is_reserved_word(std::string_view text) {
  static constexpr std::array<std::string_view, 12> kWords = {
      "null", "true", "false", "yes", "no", "on", "off", "y", "n", "nan", "inf", "infinity"};
  std::string lower(text);
  for (char& c : lower) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return std::find(kWords.begin(), kWords.end(), lower) != kWords.end();
}

// Conservative: letters, digits and _ - . / only, starting with a letter, _ or /,
// so it can never be a number, an indicator or a special value.
bool can_be_plain(std::string_view text) {
  if (text.empty()) {
    return false;
  }
  const auto first = static_cast<unsigned char>(text.front());
  if ((std::isalpha(first) == 0) && first != '_' && first != '/') {
    return false;
  }
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if ((std::isalnum(u) == 0) && c != '_' && c != '-' && c != '.' && c != '/') {
      return false;
    }
  }
  return !is_reserved_word(text);
}

std::string pad_cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n') {
      out += "<br>";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string format_double(double value) { return format_floating(value); }
std::string format_float(float value) { return format_floating(value); }

std::string format_string(std::string_view value) {
  if (can_be_plain(value)) {
    return std::string(value);
  }
  std::string out = "\"";
  for (const char c : value) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          std::array<char, 8> escaped{};
          std::snprintf(escaped.data(), escaped.size(), "\\x%02x",
                        static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += escaped.data();
        } else {
          out += c;  // UTF-8 passes through
        }
    }
  }
  return out + "\"";
}

void append_comment(std::string& out, std::size_t indent, std::string_view text) {
  while (true) {
    const std::size_t end = text.find('\n');
    const std::string_view line = text.substr(0, end);
    out.append(indent, ' ').append(line.empty() ? "#" : "# ").append(line).append("\n");
    if (end == std::string_view::npos) {
      break;
    }
    text.remove_prefix(end + 1);
  }
}

void fail_unnamed_enum(long long value) {
  throw ConfigError("enum value " + std::to_string(value) +
                    " has no name in its enum_names() table, cannot write it");
}

std::string render_markdown(const std::vector<DescribeRow>& rows) {
  std::string out = "| key | type | default | description |\n|---|---|---|---|\n";
  for (const auto& row : rows) {
    std::string value;
    if (row.required) {
      value = "required";
    } else if (!row.default_value.empty()) {
      value = "`" + pad_cell(row.default_value) + "`";
    }
    out += "| `" + pad_cell(row.key) + "` | " + pad_cell(row.type) + " | " + value + " | " +
           pad_cell(row.help) + " |\n";
  }
  return out;
}

}  // namespace cooperrisk::config::detail
