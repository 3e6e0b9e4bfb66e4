// Scalar conversions. yaml-cpp's own as<T>() is not used: it accepts a quoted "5"
// as a number, turns .nan into NaN, and its errors carry no key path.

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <system_error>

#include "config_internal.hpp"
#include "cooperrisk/core/detail/config_reader.hpp"

namespace cooperrisk::config::detail {
namespace {

// The scalar text of `node`, or an error saying `expected` (e.g. "an integer
// (uint32)"). Numbers and bools must be plain: in YAML "5" is a string.
const std::string& scalar_text(const NodeData& node, const std::string& expected,
                               bool allow_quoted) {
  if (!node.yaml.IsScalar()) {
    fail_at(node, "expected " + expected + ", got " + describe_value(node.yaml));
  }
  if (!allow_quoted && node.yaml.Tag() == "!") {
    fail_at(node, "expected " + expected + ", got " + describe_value(node.yaml),
            "remove the quotes");
  }
  return node.yaml.Scalar();
}

struct ParsedInteger {
  bool negative = false;
  std::uint64_t magnitude = 0;
  bool overflow = false;  // more than 64 bits
};

// YAML 1.2 core integers: [-+]?[0-9]+, 0x[0-9a-fA-F]+, 0o[0-7]+.
std::optional<ParsedInteger> parse_integer(std::string_view text) {
  ParsedInteger out;
  if (!text.empty() && (text.front() == '-' || text.front() == '+')) {
    out.negative = text.front() == '-';
    text.remove_prefix(1);
  }
  int base = 10;
  if (text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'o')) {
    base = text[1] == 'x' ? 16 : 8;
    text.remove_prefix(2);
  }
  if (text.empty() || text.front() == '+' || text.front() == '-') {
    return std::nullopt;
  }
  const auto [end, error] =
      std::from_chars(text.data(), text.data() + text.size(), out.magnitude, base);
  if (error == std::errc::invalid_argument || end != text.data() + text.size()) {
    return std::nullopt;
  }
  out.overflow = error == std::errc::result_out_of_range;
  return out;
}

bool is_yaml_nan(std::string_view text) {
  return text == ".nan" || text == ".NaN" || text == ".NAN";
}

bool is_yaml_inf(std::string_view text) {
  if (!text.empty() && (text.front() == '-' || text.front() == '+')) {
    text.remove_prefix(1);
  }
  return text == ".inf" || text == ".Inf" || text == ".INF";
}

[[noreturn]] void fail_non_finite(const NodeData& node, bool nan, std::string_view type) {
  fail_at(node, std::string(nan ? "NaN" : "infinity") +
                    " is not allowed, expected a finite number (" + std::string(type) + "), got " +
                    describe_value(node.yaml));
}

template <class T>
T read_floating(const NodeData& node, std::string_view type) {
  const std::string expected = "a number (" + std::string(type) + ")";
  const std::string& text = scalar_text(node, expected, false);
  if (is_yaml_nan(text)) {
    fail_non_finite(node, true, type);
  }
  if (is_yaml_inf(text)) {
    fail_non_finite(node, false, type);
  }
  if (const auto integer = parse_integer(text); integer && !integer->overflow) {
    const auto magnitude = static_cast<T>(integer->magnitude);
    return integer->negative ? -magnitude : magnitude;
  }
  std::string_view digits = text;
  if (digits.size() > 1 && digits.front() == '+') {
    digits.remove_prefix(1);
  }
  T value{};
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::invalid_argument || end != digits.data() + digits.size()) {
    fail_at(node, "expected " + expected + ", got " + describe_value(node.yaml));
  }
  if (error == std::errc::result_out_of_range) {
    fail_at(node, text + " is out of range for " + std::string(type));
  }
  if (!std::isfinite(value)) {
    fail_non_finite(node, std::isnan(value), type);  // "nan", "inf"
  }
  return value;
}

[[noreturn]] void fail_range(const NodeData& node, const std::string& text, std::string_view type,
                             const std::string& lo, const std::string& hi) {
  fail_at(node, text + " is out of range for " + std::string(type) + " [" + lo + ", " + hi + "]");
}

// An integer written as 4e6 or 1000.0: accepted when it is an exact integer.
// Returns nullopt when the text is no number at all.
std::optional<double> integral_float(const NodeData& node, const std::string& text,
                                     std::string_view type) {
  std::string_view digits = text;
  if (digits.size() > 1 && digits.front() == '+') {
    digits.remove_prefix(1);
  }
  double value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::invalid_argument || end != digits.data() + digits.size()) {
    return std::nullopt;
  }
  if (error == std::errc::result_out_of_range || !std::isfinite(value) ||
      value != std::trunc(value)) {
    fail_at(node,
            "expected an integer (" + std::string(type) + "), got " + describe_value(node.yaml));
  }
  return value;
}

constexpr double kExactDoubleLimit = 9007199254740992.0;  // 2^53

}  // namespace

bool read_bool(const Node& node) {
  const auto& data = NodeAccess::impl(node);
  const std::string& text = scalar_text(data, "a boolean (true or false)", false);
  static constexpr std::array<std::string_view, 9> kTrue = {"true", "True", "TRUE", "yes", "Yes",
                                                            "YES",  "on",   "On",   "ON"};
  static constexpr std::array<std::string_view, 9> kFalse = {"false", "False", "FALSE", "no", "No",
                                                             "NO",    "off",   "Off",   "OFF"};
  if (std::find(kTrue.begin(), kTrue.end(), text) != kTrue.end()) {
    return true;
  }
  if (std::find(kFalse.begin(), kFalse.end(), text) != kFalse.end()) {
    return false;
  }
  fail_at(data, "expected a boolean (true or false), got " + describe_value(data.yaml));
}

std::int64_t read_signed(const Node& node, std::int64_t lo, std::int64_t hi,
                         std::string_view type) {
  const auto& data = NodeAccess::impl(node);
  const std::string& text = scalar_text(data, "an integer (" + std::string(type) + ")", false);
  const auto range_error = [&] {
    fail_range(data, text, type, std::to_string(lo), std::to_string(hi));
  };
  if (const auto integer = parse_integer(text)) {
    // |lo| = hi + 1 for two's complement types.
    const auto limit = static_cast<std::uint64_t>(hi) + (integer->negative ? 1U : 0U);
    if (integer->overflow || integer->magnitude > limit) {
      range_error();
    }
    return integer->negative ? static_cast<std::int64_t>(0U - integer->magnitude)
                             : static_cast<std::int64_t>(integer->magnitude);
  }
  const auto value = integral_float(data, text, type);
  if (!value) {
    fail_at(data,
            "expected an integer (" + std::string(type) + "), got " + describe_value(data.yaml));
  }
  if (*value < static_cast<double>(lo) || *value > static_cast<double>(hi)) {
    range_error();
  }
  if (std::fabs(*value) > kExactDoubleLimit) {
    fail_at(data, text + " is not exact in floating-point notation", "write all digits");
  }
  return static_cast<std::int64_t>(*value);
}

std::uint64_t read_unsigned(const Node& node, std::uint64_t hi, std::string_view type) {
  const auto& data = NodeAccess::impl(node);
  const std::string& text = scalar_text(data, "an integer (" + std::string(type) + ")", false);
  const auto range_error = [&] { fail_range(data, text, type, "0", std::to_string(hi)); };
  if (const auto integer = parse_integer(text)) {
    if (integer->overflow || integer->magnitude > hi ||
        (integer->negative && integer->magnitude != 0)) {
      range_error();
    }
    return integer->magnitude;
  }
  const auto value = integral_float(data, text, type);
  if (!value) {
    fail_at(data,
            "expected an integer (" + std::string(type) + "), got " + describe_value(data.yaml));
  }
  if (*value < 0 || *value > static_cast<double>(hi)) {
    range_error();
  }
  if (*value > kExactDoubleLimit) {
    fail_at(data, text + " is not exact in floating-point notation", "write all digits");
  }
  return static_cast<std::uint64_t>(*value);
}

double read_double(const Node& node) {
  return read_floating<double>(NodeAccess::impl(node), "double");
}

float read_float(const Node& node) { return read_floating<float>(NodeAccess::impl(node), "float"); }

std::string read_string(const Node& node) {
  const auto& data = NodeAccess::impl(node);
  if (data.yaml.IsNull()) {
    fail_at(data, "expected a string, got null", "write \"\" for an empty string");
  }
  return scalar_text(data, "a string", true);
}

std::size_t read_enum(const Node& node, std::span<const std::string_view> names) {
  const auto& data = NodeAccess::impl(node);
  const std::string expected = "one of: " + join(names);
  const std::string& text = scalar_text(data, expected, true);
  const auto found = std::find(names.begin(), names.end(), text);
  if (found != names.end()) {
    return static_cast<std::size_t>(found - names.begin());
  }
  const std::string suggestion = closest(text, names);
  fail_at(data, "unknown value " + describe_value(data.yaml) + ", expected " + expected,
          suggestion.empty() ? std::string() : "did you mean '" + suggestion + "'?");
}

}  // namespace cooperrisk::config::detail
