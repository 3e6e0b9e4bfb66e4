#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <yaml-cpp/eventhandler.h>

#include "config_internal.hpp"
#include "cooperrisk/core/detail/config_reader.hpp"

namespace cooperrisk::config {
namespace detail {

std::string location(const std::string& source, const YAML::Mark& mark) {
  if (mark.is_null()) {
    return source;
  }
  return source + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

std::string subject(const NodeData& node) {
  return node.path.empty() ? std::string("top level") : "key '" + node.path + "'";
}

std::string describe_value(const YAML::Node& value) {
  switch (value.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Scalar: {
      std::string text = value.Scalar();
      if (text.size() > 60) {
        text = text.substr(0, 57) + "...";
      }
      // yaml-cpp tags plain scalars "?" and quoted ones "!".
      return value.Tag() == "!" ? "the quoted string \"" + text + "\"" : "'" + text + "'";
    }
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

void fail_at(const NodeData& node, std::string_view what, std::string_view hint) {
  std::string message =
      subject(node) + ": " + std::string(what) + " (" + location(*node.source, node.mark) + ")";
  if (!hint.empty()) {
    message += "; " + std::string(hint);
  }
  throw ConfigError(message);
}

namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// Optimal string alignment distance: insertions, deletions, substitutions and
// swaps of neighbours ("latnecy") all count 1, the usual typos.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) {
    d[i][0] = i;
  }
  for (std::size_t j = 0; j <= b.size(); ++j) {
    d[0][j] = j;
  }
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

std::string child_path(const NodeData& parent, std::string_view key) {
  return parent.path.empty() ? std::string(key) : parent.path + "." + std::string(key);
}

std::string in_mapping(const NodeData& node) {
  return node.path.empty() ? std::string(" at top level") : " in '" + node.path + "'";
}

}  // namespace

std::string closest(std::string_view word, std::span<const std::string_view> candidates) {
  const std::string needle = lower(word);
  const std::size_t limit = std::max<std::size_t>(1, needle.size() / 3);
  std::string best;
  std::size_t best_distance = limit + 1;
  for (const auto candidate : candidates) {
    const std::size_t distance = edit_distance(needle, lower(candidate));
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  }
  return best;
}

std::string join(std::span<const std::string_view> words) {
  std::string out;
  for (const auto word : words) {
    if (!out.empty()) {
      out += ", ";
    }
    out += word;
  }
  return out;
}

void KeyCollector::add(std::string_view key) {
  if (std::find(keys_.begin(), keys_.end(), key) != keys_.end()) {
    throw std::logic_error("visit_config visits key '" + std::string(key) + "' twice");
  }
  keys_.push_back(key);
}

void expect_mapping(const Node& node) {
  const auto& impl = NodeAccess::impl(node);
  if (impl.yaml.IsNull() || impl.yaml.IsMap()) {
    return;
  }
  fail_at(impl, "expected a mapping, got " + describe_value(impl.yaml));
}

std::size_t sequence_size(const Node& node) {
  const auto& impl = NodeAccess::impl(node);
  if (impl.yaml.IsSequence()) {
    return impl.yaml.size();
  }
  fail_at(impl, "expected a list, got " + describe_value(impl.yaml),
          impl.yaml.IsNull() ? "write [] for an empty list" : "");
}

Node element(const Node& sequence, std::size_t index) {
  const auto& impl = NodeAccess::impl(sequence);
  NodeData item;
  item.yaml = impl.yaml[index];
  item.source = impl.source;
  item.path = impl.path + "[" + std::to_string(index) + "]";
  item.mark = item.yaml.IsNull() ? impl.mark : item.yaml.Mark();
  return NodeAccess::make(std::move(item));
}

Node absent(const Node& mapping, std::string_view key) {
  const auto& impl = NodeAccess::impl(mapping);
  NodeData data;
  data.source = impl.source;
  data.path = child_path(impl, key);
  data.mark = impl.key_mark;
  return NodeAccess::make(std::move(data));
}

void check_keys(const Node& mapping, std::span<const std::string_view> known_keys) {
  const auto& impl = NodeAccess::impl(mapping);
  if (!impl.yaml.IsMap()) {
    return;
  }
  std::vector<std::pair<std::string, YAML::Mark>> seen;
  // Entries by value: yaml-cpp iterators hand out temporaries (a reference to
  // it->first dangles).
  for (const auto& entry : impl.yaml) {
    const YAML::Node key = entry.first;
    const std::string where = " (" + location(*impl.source, key.Mark()) + ")";
    if (!key.IsScalar()) {
      throw ConfigError("key" + in_mapping(impl) + " is " + describe_value(key) +
                        ", expected a name" + where);
    }
    const std::string& name = key.Scalar();
    const auto previous = std::find_if(seen.begin(), seen.end(),
                                       [&](const auto& earlier) { return earlier.first == name; });
    if (previous != seen.end()) {
      std::string message = "duplicate key '";
      message.append(name).append("'").append(in_mapping(impl)).append(where);
      message.append("; first given at line ").append(std::to_string(previous->second.line + 1));
      throw ConfigError(message);
    }
    seen.emplace_back(name, key.Mark());
    if (std::find(known_keys.begin(), known_keys.end(), name) != known_keys.end()) {
      continue;
    }
    std::string message = "unknown key '";
    message.append(name).append("'").append(in_mapping(impl)).append(where);
    const std::string suggestion = closest(name, known_keys);
    if (!suggestion.empty()) {
      message += "; did you mean '" + suggestion + "'?";
    } else if (known_keys.empty()) {
      message += "; this mapping takes no keys";
    } else {
      message += "; known keys: " + join(known_keys);
    }
    throw ConfigError(message);
  }
}

void fail_missing(const Node& mapping, std::string_view key, std::string_view type,
                  std::string_view help) {
  const auto& impl = NodeAccess::impl(mapping);
  // Point at the mapping's own key ("link:"); the root has no useful position.
  const YAML::Mark mark = !impl.key_mark.is_null()
                              ? impl.key_mark
                              : (impl.path.empty() ? YAML::Mark::null_mark() : impl.mark);
  std::string message = "missing required key '" + std::string(key) + "'" + in_mapping(impl) +
                        " (" + location(*impl.source, mark) + "); expected " + std::string(type);
  if (!help.empty()) {
    message += ": " + std::string(help);
  }
  throw ConfigError(message);
}

}  // namespace detail

const std::string& Node::source_name() const { return *impl_->source; }
const std::string& Node::key_path() const { return impl_->path; }
std::string Node::location() const { return detail::location(*impl_->source, impl_->mark); }
bool Node::is_null() const { return impl_->yaml.IsNull(); }
bool Node::is_mapping() const { return impl_->yaml.IsMap(); }

std::optional<Node> Node::child(std::string_view key) const {
  const detail::NodeData& impl = *impl_;
  if (impl.yaml.IsNull()) {
    return std::nullopt;
  }
  if (!impl.yaml.IsMap()) {
    detail::fail_at(impl, "expected a mapping, got " + detail::describe_value(impl.yaml));
  }
  for (const auto& entry : impl.yaml) {
    const YAML::Node entry_key = entry.first;
    if (!entry_key.IsScalar() || entry_key.Scalar() != key) {
      continue;
    }
    detail::NodeData value;
    value.yaml = entry.second;
    value.source = impl.source;
    value.path = detail::child_path(impl, key);
    value.key_mark = entry_key.Mark();
    value.mark = value.yaml.IsNull() ? value.key_mark : value.yaml.Mark();
    return detail::NodeAccess::make(std::move(value));
  }
  return std::nullopt;
}

namespace {

/// Records where each document starts; everything else is ignored.
struct DocumentStarts final : YAML::EventHandler {
  std::vector<YAML::Mark> marks;
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& /*mark*/, YAML::anchor_t /*anchor*/) override {}
  void OnAlias(const YAML::Mark& /*mark*/, YAML::anchor_t /*anchor*/) override {}
  void OnScalar(const YAML::Mark& /*mark*/, const std::string& /*tag*/, YAML::anchor_t /*anchor*/,
                const std::string& /*value*/) override {}
  void OnSequenceStart(const YAML::Mark& /*mark*/, const std::string& /*tag*/,
                       YAML::anchor_t /*anchor*/, YAML::EmitterStyle::value /*style*/) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& /*mark*/, const std::string& /*tag*/, YAML::anchor_t /*anchor*/,
                  YAML::EmitterStyle::value /*style*/) override {}
  void OnMapEnd() override {}
};

}  // namespace

Node parse_string(std::string_view yaml, std::string_view source_name) {
  auto source = std::make_shared<const std::string>(source_name);
  // yaml-cpp 0.7 loops forever on some inputs holding a NUL byte (",\0\0" is one; found
  // by fuzz_config_yaml), and YAML text has none: refuse it first.
  if (const auto nul = yaml.find('\0'); nul != std::string_view::npos) {
    const auto line = std::count(yaml.begin(), yaml.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
    const auto line_start = yaml.rfind('\n', nul);
    const auto column = line_start == std::string_view::npos ? nul : nul - line_start - 1;
    throw ConfigError("not a YAML text file: a NUL byte at " + *source + ":" +
                      std::to_string(line + 1) + ":" + std::to_string(column + 1));
  }
  // One document: yaml-cpp's LoadAll never ends on some inputs (a ',' right after a
  // top-level node, e.g. "[1],": its parser keeps reporting empty documents; found by
  // fuzz_config_yaml). So the documents are counted with the parser, up to the second,
  // and the first is then loaded alone.
  YAML::Node document;
  try {
    std::istringstream in{std::string(yaml)};
    YAML::Parser parser(in);
    DocumentStarts starts;
    int documents = 0;
    while (documents < 2 && parser.HandleNextDocument(starts)) ++documents;
    if (documents > 1) {
      throw ConfigError("expected one YAML document, found a second one (" +
                        detail::location(*source, starts.marks.at(1)) + ")");
    }
    if (documents == 1) document = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    throw ConfigError("YAML syntax error: " + e.msg + " (" + detail::location(*source, e.mark) +
                      ")");
  }
  detail::NodeData root;
  root.yaml = document;
  root.source = std::move(source);
  root.mark = root.yaml.Mark();
  return detail::NodeAccess::make(std::move(root));
}

Node parse_file(const std::filesystem::path& file) {
  const std::string name = file.string();
  errno = 0;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> stream(std::fopen(name.c_str(), "rb"),
                                                         &std::fclose);
  auto fail = [&name](int error) {
    throw ConfigError("cannot read config file '" + name +
                      "': " + std::generic_category().message(error));
  };
  if (!stream) {
    fail(errno);
  }
  std::string text;
  std::array<char, 1 << 14> buffer{};
  std::size_t count = 0;
  while ((count = std::fread(buffer.data(), 1, buffer.size(), stream.get())) > 0) {
    text.append(buffer.data(), count);
  }
  if (std::ferror(stream.get()) != 0) {
    fail(errno);  // e.g. EISDIR: fopen opens directories
  }
  return parse_string(text, name);
}

}  // namespace cooperrisk::config
