// A strict check of a PCD header before PCL sees the file: PCL 1.13's PCDReader crashes
// (SIGSEGV) on some malformed headers instead of returning an error, so only files whose
// header is consistent and whose binary payload is large enough are handed to it.
#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "opv2v_detail.hpp"

namespace cooperrisk::io::detail {
namespace {

constexpr std::size_t kMaxHeaderBytes = std::size_t{64} * 1024;

// Split like PCL does (space, tab and CR separate; other bytes belong to a token), so the
// check sees the same tokens PCL will parse.
std::vector<std::string> tokens(const std::string& line) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (true) {
    const auto start = line.find_first_not_of(" \t\r", pos);
    if (start == std::string::npos) return out;
    pos = line.find_first_of(" \t\r", start);
    out.push_back(line.substr(start, pos == std::string::npos ? std::string::npos : pos - start));
    if (pos == std::string::npos) return out;
  }
}

// A whole-token number of the field's type (F: any float spelling from_chars takes,
// including nan/inf, which the reader later drops; I/U: an integer).
bool is_number(const std::string& s, const std::string& type) {
  const char* end = s.data() + s.size();
  if (type == "F") {
    double d = 0.0;
    const auto [ptr, ec] = std::from_chars(s.data(), end, d);
    return ec == std::errc{} && ptr == end;
  }
  if (type == "U" && !s.empty() && s[0] == '-') return false;
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  return ec == std::errc{} && ptr == end;
}

bool to_size(const std::string& s, std::size_t& out) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && ec == std::errc{} && ptr == s.data() + s.size();
}

// The header lines up to DATA, with the per-field lists kept for the layout checks.
class HeaderChecker {
 public:
  HeaderChecker(std::ifstream& in, PcdHeader& h) : in_(in), h_(h) {}

  std::string check(const std::string& path) {
    if (auto p = read_lines(); !p.empty()) return p;
    if (auto p = check_layout(); !p.empty()) return p;
    std::error_code ec;
    const std::uintmax_t file_size = std::filesystem::file_size(path, ec);
    if (ec) return "cannot get the file size: " + ec.message();
    const std::uintmax_t payload = file_size - std::min<std::uintmax_t>(file_size, h_.data_offset);
    if (h_.data == "binary" && payload < h_.points * h_.point_bytes) {
      return "truncated point cloud (" + std::to_string(payload) + " bytes of point data, the " +
             "header declares " + std::to_string(h_.points) + " points of " +
             std::to_string(h_.point_bytes) + " bytes)";
    }
    if (h_.data == "ascii") return check_ascii_body();
    if (h_.data == "binary_compressed") return check_compressed_sizes(payload);
    return {};
  }

 private:
  std::string read_lines() {
    std::size_t consumed = 0;
    for (std::string line; std::getline(in_, line);) {
      ++line_no_;
      consumed += line.size() + 1;
      if (consumed > kMaxHeaderBytes) return "no DATA line in the first 64 KiB (not a PCD file?)";
      const auto t = tokens(line);
      if (t.empty() || t[0][0] == '#') continue;
      if (auto p = read_line(t[0], {t.begin() + 1, t.end()}); !p.empty()) return p;
      if (t[0] == "DATA") {
        h_.data_offset = consumed;
        return {};
      }
    }
    return "no DATA line (not a PCD file?)";
  }

  std::string read_line(const std::string& key, const std::vector<std::string>& values) {
    const auto numbers = [&values](std::vector<std::size_t>& out) {
      out.resize(values.size());
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (!to_size(values[i], out[i])) return false;
      }
      return true;
    };
    std::vector<std::size_t> one;
    if (key == "VERSION") return {};
    if (key == "VIEWPOINT") {
      // Ignored by the reader (OPV2V writes the identity), but PCL rejects a bad one.
      const bool ok =
          values.size() == 7 && std::all_of(values.begin(), values.end(),
                                            [](const auto& v) { return is_number(v, "F"); });
      return ok ? "" : "VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)";
    }
    if (key == "FIELDS") {
      h_.fields = values;
    } else if (key == "SIZE") {
      if (!numbers(sizes_)) return "SIZE has a value that is not a byte count";
    } else if (key == "TYPE") {
      types_ = values;
    } else if (key == "COUNT") {
      if (!numbers(counts_)) return "COUNT has a value that is not a count";
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      if (values.size() != 1 || !numbers(one)) return key + " is not a single count";
      (key == "WIDTH" ? h_.width : key == "HEIGHT" ? h_.height : h_.points) = one[0];
      have_width_ = have_width_ || key == "WIDTH";
      have_points_ = have_points_ || key == "POINTS";
    } else if (key == "DATA") {
      if (values.size() != 1) return "DATA line without a format";
      h_.data = values[0];
    } else {
      return "unexpected header line starting with '" + key + "' (not a PCD file?)";
    }
    return {};
  }

  std::string check_layout() {
    if (h_.data != "ascii" && h_.data != "binary" && h_.data != "binary_compressed") {
      return "DATA format '" + h_.data + "' is not ascii, binary or binary_compressed";
    }
    if (h_.fields.empty()) return "no FIELDS line";
    if (counts_.empty()) counts_.assign(h_.fields.size(), 1);
    if (sizes_.size() != h_.fields.size() || types_.size() != h_.fields.size() ||
        counts_.size() != h_.fields.size()) {
      return "FIELDS, SIZE, TYPE and COUNT have different lengths";
    }
    h_.point_bytes = 0;
    // Bounds that keep a point's size far from overflow (and far above any real layout:
    // PCL's own files hold counts of at most a few hundred, e.g. FPFH's 33).
    constexpr std::size_t kMaxFieldCount = std::size_t{1} << 16;
    constexpr std::size_t kMaxFields = 1024;
    if (h_.fields.size() > kMaxFields) return "implausible FIELDS (more than 1024 fields)";
    for (std::size_t i = 0; i < h_.fields.size(); ++i) {
      if (counts_[i] > kMaxFieldCount) {
        return "field '" + h_.fields[i] + "' has an implausible COUNT " +
               std::to_string(counts_[i]) + " (more than 65536)";
      }
      const std::size_t size = sizes_[i];
      const bool size_ok = size == 1 || size == 2 || size == 4 || size == 8;
      if (!size_ok || (types_[i] != "F" && types_[i] != "I" && types_[i] != "U") ||
          (types_[i] == "F" && size < 4) || counts_[i] == 0) {
        return "field '" + h_.fields[i] + "' has an unsupported SIZE/TYPE/COUNT";
      }
      h_.point_bytes += size * counts_[i];
    }
    if (!have_width_ || !have_points_) return "missing WIDTH or POINTS";
    // Bounds that keep the size products below overflow (and far above any real scan).
    constexpr std::size_t kMaxPoints = std::size_t{1} << 32;
    if (h_.width > kMaxPoints || h_.height > kMaxPoints || h_.points > kMaxPoints) {
      return "implausible point count (more than 2^32)";
    }
    if (h_.width * h_.height != h_.points) {
      return "WIDTH x HEIGHT (" + std::to_string(h_.width) + " x " + std::to_string(h_.height) +
             ") differs from POINTS (" + std::to_string(h_.points) + ")";
    }
    return {};
  }

  // PCL turns a token it cannot parse into 0 without a word, so every token is checked.
  std::string check_ascii_body() {
    std::vector<std::string> column_type;
    for (std::size_t i = 0; i < h_.fields.size(); ++i) {
      column_type.insert(column_type.end(), counts_[i], types_[i]);
    }
    std::size_t rows = 0;
    for (std::string line; std::getline(in_, line);) {
      ++line_no_;
      const auto t = tokens(line);
      if (t.empty()) continue;
      const std::string where = "line " + std::to_string(line_no_) + ": ";
      if (++rows > h_.points) {
        return where + "more points than the header's POINTS " + std::to_string(h_.points);
      }
      if (t.size() != column_type.size()) {
        return where + std::to_string(t.size()) + " values, expected " +
               std::to_string(column_type.size());
      }
      for (std::size_t i = 0; i < t.size(); ++i) {
        if (!is_number(t[i], column_type[i])) {
          return where + "value " + std::to_string(i + 1) + " '" + t[i] +
                 "' is not a number of type " + column_type[i];
        }
      }
    }
    if (rows < h_.points) {
      return "truncated point cloud (" + std::to_string(rows) + " of the header's " +
             std::to_string(h_.points) + " points in the ASCII data)";
    }
    return {};
  }

  // binary_compressed: two little-endian uint32 (compressed, uncompressed size), then LZF.
  std::string check_compressed_sizes(std::uintmax_t payload) {
    std::array<std::uint32_t, 2> sz{};
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(h_.data_offset));
    if (payload < sizeof(sz) || !in_.read(reinterpret_cast<char*>(sz.data()), sizeof(sz))) {
      return "truncated point cloud (no compressed-size words after DATA)";
    }
    if (sz[0] > payload - sizeof(sz)) {
      return "truncated point cloud (" + std::to_string(payload - sizeof(sz)) +
             " bytes of compressed data, its size word says " + std::to_string(sz[0]) + ")";
    }
    if (sz[1] != h_.points * h_.point_bytes) {
      return "compressed data unpacks to " + std::to_string(sz[1]) + " bytes, the header " +
             "declares " + std::to_string(h_.points) + " points of " +
             std::to_string(h_.point_bytes) + " bytes";
    }
    return {};
  }

  std::ifstream& in_;
  PcdHeader& h_;
  std::vector<std::size_t> sizes_;
  std::vector<std::size_t> counts_;
  std::vector<std::string> types_;
  bool have_width_{false};
  bool have_points_{false};
  std::size_t line_no_{0};
};

}  // namespace

std::string check_pcd_header(const std::string& path, PcdHeader& header) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot open file";
  header = PcdHeader{};
  return HeaderChecker(in, header).check(path);
}

}  // namespace cooperrisk::io::detail
