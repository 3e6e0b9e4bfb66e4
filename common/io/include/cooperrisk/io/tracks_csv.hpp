// Tracks CSV: the project's exchange format for real trajectories (REFERENCE.md §5), one
// row per object and time:
//
//   scene_id,track_id,timestamp_s,type,x_m,y_m,heading_rad,speed_mps,length_m,width_m
//
// Frame and units: the scene's own planar frame, used as the map frame (metres, x east,
// y north); heading in radians, CCW from +x; speed in m/s along the heading (signed:
// negative when reversing); time in seconds; length/width are full sizes in metres.
// Errors: no function throws; messages name the source, the line (1-based, the header
// is line 1), the column and what was expected, e.g.
//   tracks.csv:17: column speed_mps: "abc" is not a number
// Threading: free functions without shared state; safe to call concurrently.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cooperrisk/io/commonroad.hpp"
#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::io {

/// The header line, exactly (the reader also accepts it with a UTF-8 byte-order mark).
inline constexpr std::string_view kTracksCsvHeader =
    "scene_id,track_id,timestamp_s,type,x_m,y_m,heading_rad,speed_mps,length_m,width_m";

/// The `type` column. The numeric order is the order of kTrackTypeNames.
enum class TrackType : std::uint8_t {
  kCar,
  kTruck,
  kBus,
  kPedestrian,
  kCyclist,
  kMotorcycle,
  kOther
};

/// The names written in the `type` column, indexed by TrackType.
inline constexpr std::array<std::string_view, 7> kTrackTypeNames = {
    "car", "truck", "bus", "pedestrian", "cyclist", "motorcycle", "other"};

/// The column name of `type` (e.g. "cyclist").
[[nodiscard]] std::string_view to_string(TrackType type);
/// The type named exactly `name` (lower case, as written by the writer), if any.
[[nodiscard]] std::optional<TrackType> track_type_from_string(std::string_view name);
/// The message class of a track type; kOther becomes msg::ObjectClass::kUnknown.
[[nodiscard]] msg::ObjectClass to_object_class(TrackType type);

/// One CSV row: the state of one object at one time.
struct TrackRow {
  /// Scene (recording) the track belongs to; non-empty, without ',', '"', CR or LF and
  /// without leading or trailing blanks.
  std::string scene_id;
  /// Object id, unique within the scene.
  std::int64_t track_id{0};
  double timestamp_s{0.0};
  TrackType type{TrackType::kOther};
  /// Centre of the object [m].
  double x_m{0.0};
  double y_m{0.0};
  double heading_rad{0.0};
  double speed_mps{0.0};
  /// Full sizes [m], >= 0 (0: the source gave no size, e.g. pedestrians in some datasets).
  double length_m{0.0};
  double width_m{0.0};
  bool operator==(const TrackRow&) const = default;
};

/// What to do with a row that does not parse or is out of range.
enum class BadRowPolicy {
  /// The first bad row makes the whole read fail (the default).
  kFail,
  /// Bad rows are skipped, counted and the first messages kept; a bad header, an
  /// unreadable file or an empty text still fail.
  kSkip,
};

struct TracksCsvOptions {
  BadRowPolicy bad_rows{BadRowPolicy::kFail};
  /// With kSkip: how many skip messages TracksCsv::problems keeps (the count is exact).
  std::size_t max_problems{20};
};

/// The rows of a file, in file order.
struct TracksCsv {
  std::vector<TrackRow> rows;
  /// Rows skipped under BadRowPolicy::kSkip (always 0 under kFail).
  std::size_t skipped_rows{0};
  /// Messages of the first TracksCsvOptions::max_problems skipped rows.
  std::vector<std::string> problems;
};

/// Parses `text`; `source_name` prefixes every message (e.g. a file name). Accepted:
/// LF or CRLF line endings, a missing or present final newline, empty lines (skipped),
/// blanks around fields (trimmed). Rejected (a bad row): wrong column count, a number that
/// does not parse or is NaN/infinite, a non-integer track_id, an unknown type, a negative
/// size, an empty scene_id or one containing '"'. A missing or different header is always
/// fatal; the message names the first column that differs.
[[nodiscard]] ReadResult<TracksCsv> read_tracks_csv_string(std::string_view text,
                                                           std::string_view source_name,
                                                           const TracksCsvOptions& options = {});

/// Reads file `path`; messages are prefixed with the file name (without directories).
[[nodiscard]] ReadResult<TracksCsv> read_tracks_csv_file(const std::string& path,
                                                         const TracksCsvOptions& options = {});

/// Outcome of a write; `error` is empty on success.
struct WriteStatus {
  std::string error;
  [[nodiscard]] bool ok() const { return error.empty(); }
};

/// The CSV text (header + one LF-terminated line per row, in the given order). Numbers are
/// written in the shortest form that reads back to the identical double (std::to_chars),
/// so write -> read is bit-exact. Fails, naming the row (0-based) and the column, on a row
/// the reader would reject (non-finite number, negative size, bad scene_id); nothing is
/// returned then.
[[nodiscard]] ReadResult<std::string> write_tracks_csv(const std::vector<TrackRow>& rows);

/// Writes write_tracks_csv(rows) to `path` (replacing it); messages are prefixed with the
/// file name. On failure the file may be missing or partly written.
[[nodiscard]] WriteStatus write_tracks_csv_file(const std::string& path,
                                                const std::vector<TrackRow>& rows);

/// The rows of one object, sorted by timestamp_s (rows with equal times keep their order).
struct Track {
  std::string scene_id;
  std::int64_t track_id{0};
  std::vector<TrackRow> rows;
};

/// Groups rows by (scene_id, track_id); tracks are sorted by scene_id, then track_id.
/// Type and size are per row, as in the file (the grouping does not check they agree).
[[nodiscard]] std::vector<Track> group_tracks(const std::vector<TrackRow>& rows);

/// CommonRoad obstacle type -> track type: car, truck, bus, pedestrian, motorcycle map to
/// themselves, "bicycle" -> kCyclist, "taxi" -> kCar, anything else (including "unknown",
/// "priorityVehicle", "parkedVehicle") -> kOther.
[[nodiscard]] TrackType track_type_from_commonroad(std::string_view obstacle_type);

/// One row per obstacle state: scene_id = benchmark_id, track_id = obstacle id,
/// timestamp_s = time_step * time_step_s, x/y/heading/speed from the state, length/width
/// from the rectangle. Obstacles in file order, states in time order (as read).
[[nodiscard]] std::vector<TrackRow> tracks_from_commonroad(const CommonRoadScenario& scenario);

}  // namespace cooperrisk::io
