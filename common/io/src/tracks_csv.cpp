// Tracks CSV reader and writer. The reader works on string_views into the text (one
// allocation per row, for scene_id) because real recordings have millions of rows.
#include "cooperrisk/io/tracks_csv.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "text_file.hpp"

namespace cooperrisk::io {
namespace {

constexpr std::size_t kColumnCount = 10;
constexpr std::array<std::string_view, kColumnCount> kColumns = {
    "scene_id", "track_id",    "timestamp_s", "type",     "x_m",
    "y_m",      "heading_rad", "speed_mps",   "length_m", "width_m"};
enum Column : std::size_t {
  kScene,
  kTrack,
  kTime,
  kType,
  kX,
  kY,
  kHeading,
  kSpeed,
  kLength,
  kWidth
};

constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

std::string_view trim_blanks(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::string in_quotes(std::string_view s) { return "\"" + std::string(s) + "\""; }

// Splits `line` at every ',' (no quoting: the format forbids ',' and '"' in fields).
void split_fields(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    out.push_back(trim_blanks(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) return;
    start = comma + 1;
  }
}

std::string allowed_types() {
  std::string s;
  for (const auto name : kTrackTypeNames) s += (s.empty() ? "" : ", ") + std::string(name);
  return s;
}

// Each parser returns the problem (without the "column ..." prefix), empty on success.
std::string parse_number(std::string_view text, double& out) {
  if (text.empty()) return "is empty, expected a number";
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  if (ec == std::errc::result_out_of_range) return in_quotes(text) + " is out of range";
  if (ec != std::errc{} || ptr != end) return in_quotes(text) + " is not a number";
  if (!std::isfinite(out)) return in_quotes(text) + " is not a finite number";
  return {};
}

std::string parse_size(std::string_view text, double& out) {
  auto problem = parse_number(text, out);
  if (problem.empty() && out < 0.0)
    problem = in_quotes(text) + " is negative, expected a size >= 0";
  return problem;
}

std::string parse_track_id(std::string_view text, std::int64_t& out) {
  if (text.empty()) return "is empty, expected an integer";
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  if (ec == std::errc::result_out_of_range) return in_quotes(text) + " is out of range (64-bit)";
  if (ec != std::errc{} || ptr != end) return in_quotes(text) + " is not an integer";
  return {};
}

std::string check_scene_id(std::string_view id) {
  if (id.empty()) return "is empty";
  if (id.find('"') != std::string_view::npos) {
    return in_quotes(id) + " contains '\"' (quoted fields are not supported)";
  }
  return {};
}

// Parses the 10 trimmed fields; the message names the column ("column x_m: ...").
std::string parse_row(const std::vector<std::string_view>& f, TrackRow& row) {
  std::string problem;
  std::size_t column = kScene;
  const auto failed = [&](std::string p) {
    problem = std::move(p);
    return !problem.empty();
  };
  if (failed(check_scene_id(f[kScene]))) {
    column = kScene;
  } else if (failed(parse_track_id(f[kTrack], row.track_id))) {
    column = kTrack;
  } else if (failed(parse_number(f[kTime], row.timestamp_s))) {
    column = kTime;
  } else if (const auto type = track_type_from_string(f[kType]); !type) {
    column = kType;
    problem =
        in_quotes(f[kType]) + " is not a known type (expected one of: " + allowed_types() + ")";
  } else {
    row.type = *type;
    const std::array<std::pair<std::size_t, double*>, 4> numbers = {
        {{kX, &row.x_m}, {kY, &row.y_m}, {kHeading, &row.heading_rad}, {kSpeed, &row.speed_mps}}};
    for (const auto& [c, dst] : numbers) {
      if (failed(parse_number(f[c], *dst))) {
        column = c;
        break;
      }
    }
    if (problem.empty() && failed(parse_size(f[kLength], row.length_m))) column = kLength;
    if (problem.empty() && failed(parse_size(f[kWidth], row.width_m))) column = kWidth;
  }
  if (problem.empty()) {
    row.scene_id = std::string(f[kScene]);
    return {};
  }
  return "column " + std::string(kColumns[column]) + ": " + problem;
}

// Empty if the header line is exactly kTracksCsvHeader (blanks around names allowed).
std::string check_header(std::string_view line) {
  std::vector<std::string_view> names;
  split_fields(line, names);
  const std::string expected = " (the header must be \"" + std::string(kTracksCsvHeader) + "\")";
  if (line.empty()) return "the header line is empty" + expected;
  for (std::size_t i = 0; i < std::min(names.size(), kColumnCount); ++i) {
    if (names[i] != kColumns[i]) {
      return "header column " + std::to_string(i + 1) + " is " + in_quotes(names[i]) +
             ", expected " + in_quotes(kColumns[i]) + expected;
    }
  }
  if (names.size() != kColumnCount) {
    return "header has " + std::to_string(names.size()) + " columns, expected " +
           std::to_string(kColumnCount) + expected;
  }
  return {};
}

// The next line of `text` from `pos` (without LF and one trailing CR); advances `pos`.
std::string_view next_line(std::string_view text, std::size_t& pos) {
  const auto lf = text.find('\n', pos);
  auto line = text.substr(pos, lf == std::string_view::npos ? std::string_view::npos : lf - pos);
  pos = lf == std::string_view::npos ? text.size() : lf + 1;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

void append_double(std::string& out, double v) {
  std::array<char, 32> buf{};  // the longest shortest-round-trip double is 24 characters
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), ec == std::errc{} ? end : buf.data());
}

// The writer's check of one row: empty if the reader would accept what is written.
std::string check_for_write(const TrackRow& r) {
  std::string problem;
  std::size_t column = kScene;
  if (auto p = check_scene_id(r.scene_id); !p.empty()) {
    problem = std::move(p);
  } else if (r.scene_id.find_first_of(",\r\n") != std::string::npos ||
             trim_blanks(r.scene_id).size() != r.scene_id.size()) {
    problem = in_quotes(r.scene_id) + " contains ',', CR, LF or leading/trailing blanks";
  } else if (static_cast<std::size_t>(r.type) >= kTrackTypeNames.size()) {
    column = kType;
    problem = "value " + std::to_string(static_cast<int>(r.type)) + " is not a TrackType";
  } else {
    const std::array<std::pair<std::size_t, double>, 7> numbers = {{{kTime, r.timestamp_s},
                                                                    {kX, r.x_m},
                                                                    {kY, r.y_m},
                                                                    {kHeading, r.heading_rad},
                                                                    {kSpeed, r.speed_mps},
                                                                    {kLength, r.length_m},
                                                                    {kWidth, r.width_m}}};
    for (const auto& [c, v] : numbers) {
      std::string text;
      append_double(text, v);
      if (!std::isfinite(v)) {
        problem = text + " is not a finite number";
      } else if ((c == kLength || c == kWidth) && v < 0.0) {
        problem = text + " is negative, expected a size >= 0";
      }
      if (!problem.empty()) {
        column = c;
        break;
      }
    }
  }
  return problem.empty() ? problem : "column " + std::string(kColumns[column]) + ": " + problem;
}

}  // namespace

std::string_view to_string(TrackType type) {
  const auto i = static_cast<std::size_t>(type);
  return i < kTrackTypeNames.size() ? kTrackTypeNames[i] : std::string_view("invalid");
}

std::optional<TrackType> track_type_from_string(std::string_view name) {
  for (std::size_t i = 0; i < kTrackTypeNames.size(); ++i) {
    if (kTrackTypeNames[i] == name) return static_cast<TrackType>(i);
  }
  return std::nullopt;
}

msg::ObjectClass to_object_class(TrackType type) {
  switch (type) {
    case TrackType::kCar:
      return msg::ObjectClass::kCar;
    case TrackType::kTruck:
      return msg::ObjectClass::kTruck;
    case TrackType::kBus:
      return msg::ObjectClass::kBus;
    case TrackType::kPedestrian:
      return msg::ObjectClass::kPedestrian;
    case TrackType::kCyclist:
      return msg::ObjectClass::kCyclist;
    case TrackType::kMotorcycle:
      return msg::ObjectClass::kMotorcycle;
    case TrackType::kOther:
      break;
  }
  return msg::ObjectClass::kUnknown;
}

ReadResult<TracksCsv> read_tracks_csv_string(std::string_view text, std::string_view source_name,
                                             const TracksCsvOptions& options) {
  const std::string source(source_name);
  if (text.substr(0, kUtf8Bom.size()) == kUtf8Bom) text.remove_prefix(kUtf8Bom.size());
  if (text.empty()) {
    return {std::nullopt, source + ": empty input, expected the header line \"" +
                              std::string(kTracksCsvHeader) + "\""};
  }
  std::size_t pos = 0;
  if (auto problem = check_header(next_line(text, pos)); !problem.empty()) {
    return {std::nullopt, source + ":1: " + problem};
  }
  TracksCsv out;
  std::vector<std::string_view> fields;
  fields.reserve(kColumnCount + 1);
  for (std::size_t line_no = 2; pos < text.size(); ++line_no) {
    const auto line = next_line(text, pos);
    if (trim_blanks(line).empty()) continue;
    split_fields(line, fields);
    TrackRow row;
    std::string problem = fields.size() == kColumnCount
                              ? parse_row(fields, row)
                              : "expected " + std::to_string(kColumnCount) + " columns, got " +
                                    std::to_string(fields.size());
    if (problem.empty()) {
      out.rows.push_back(std::move(row));
      continue;
    }
    problem = source + ":" + std::to_string(line_no) + ": " + problem;
    if (options.bad_rows == BadRowPolicy::kFail) return {std::nullopt, std::move(problem)};
    ++out.skipped_rows;
    if (out.problems.size() < options.max_problems) out.problems.push_back(std::move(problem));
  }
  return {std::move(out), {}};
}

ReadResult<TracksCsv> read_tracks_csv_file(const std::string& path,
                                           const TracksCsvOptions& options) {
  const std::string name = std::filesystem::path(path).filename().string();
  auto text = detail::read_text_file(path, name);
  if (!text.ok()) return {std::nullopt, std::move(text.error)};
  return read_tracks_csv_string(*text.value, name, options);
}

ReadResult<std::string> write_tracks_csv(const std::vector<TrackRow>& rows) {
  std::string out(kTracksCsvHeader);
  out += '\n';
  out.reserve(out.size() + rows.size() * 96);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const TrackRow& r = rows[i];
    if (auto problem = check_for_write(r); !problem.empty()) {
      return {std::nullopt, "row " + std::to_string(i) + " (scene " + in_quotes(r.scene_id) +
                                ", track " + std::to_string(r.track_id) + "): " + problem};
    }
    out += r.scene_id;
    out += ',';
    out += std::to_string(r.track_id);
    out += ',';
    append_double(out, r.timestamp_s);
    out += ',';
    out += to_string(r.type);
    for (const double v : {r.x_m, r.y_m, r.heading_rad, r.speed_mps, r.length_m, r.width_m}) {
      out += ',';
      append_double(out, v);
    }
    out += '\n';
  }
  return {std::move(out), {}};
}

WriteStatus write_tracks_csv_file(const std::string& path, const std::vector<TrackRow>& rows) {
  const std::string name = std::filesystem::path(path).filename().string();
  auto text = write_tracks_csv(rows);
  if (!text.ok()) return {name + ": " + text.error};
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out.is_open()) return {name + ": cannot open file '" + path + "' for writing"};
  out.write(text.value->data(), static_cast<std::streamsize>(text.value->size()));
  out.close();
  if (out.fail()) return {name + ": cannot write file '" + path + "'"};
  return {};
}

}  // namespace cooperrisk::io
