// Tracks CSV rows -> the tracks of one scene -> track replay.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cooperrisk/io/tracks_csv.hpp"
#include "replay_track_source.hpp"

namespace cooperrisk::sim {

ReplayResult make_tracks_csv_replay(const std::vector<io::TrackRow>& rows,
                                    std::optional<map::LaneGraph> lane_graph,
                                    const TracksCsvReplayConfig& config) {
  if (config.time_origin_s && !std::isfinite(*config.time_origin_s)) {
    return {nullptr, "time_origin_s: not a finite number", {}};
  }
  std::vector<io::TrackRow> scene_rows;
  std::set<std::string> scenes;
  for (const auto& row : rows) {
    scenes.insert(row.scene_id);
    if (row.scene_id == config.scene_id) scene_rows.push_back(row);
  }
  if (scene_rows.empty()) {
    std::string available;
    for (const auto& s : scenes) available += (available.empty() ? "" : ", ") + s;
    return {nullptr,
            "scene_id: no rows of scene \"" + config.scene_id + "\" (the tracks have " +
                (scenes.empty() ? std::string("no rows") : "scenes: " + available) + ")",
            {}};
  }
  double origin_s = scene_rows.front().timestamp_s;
  for (const auto& row : scene_rows) origin_s = std::min(origin_s, row.timestamp_s);
  if (config.time_origin_s) origin_s = *config.time_origin_s;

  std::vector<detail::ReplayTrack> tracks;
  for (const auto& t : io::group_tracks(scene_rows)) {
    const auto id = detail::to_object_id(t.track_id);
    if (!id) {
      return {nullptr,
              "track " + std::to_string(t.track_id) + " (scene \"" + config.scene_id +
                  "\"): track_id does not fit an object id [0, 4294967295]",
              {}};
    }
    detail::ReplayTrack& track = tracks.emplace_back();
    track.object_id = *id;
    // Type and size are per row in the format; a replayed object keeps its first row's.
    track.object_class = io::to_object_class(t.rows.front().type);
    track.length_m = t.rows.front().length_m;
    track.width_m = t.rows.front().width_m;
    track.samples.reserve(t.rows.size());
    for (const auto& r : t.rows) {
      track.samples.push_back({r.timestamp_s - origin_s, r.x_m, r.y_m, r.heading_rad, r.speed_mps});
    }
  }
  return detail::make_track_replay(std::move(tracks), std::move(lane_graph), config.agents,
                                   {"track", "scene \"" + config.scene_id + "\""});
}

}  // namespace cooperrisk::sim
