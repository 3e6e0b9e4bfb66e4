// Grouping of track rows and the CommonRoad -> tracks conversion.
#include <algorithm>

#include "cooperrisk/io/tracks_csv.hpp"

namespace cooperrisk::io {

std::vector<Track> group_tracks(const std::vector<TrackRow>& rows) {
  std::vector<TrackRow> sorted = rows;
  // Stable, so rows with equal (scene, track, time) keep their input order.
  std::stable_sort(sorted.begin(), sorted.end(), [](const TrackRow& a, const TrackRow& b) {
    if (a.scene_id != b.scene_id) return a.scene_id < b.scene_id;
    if (a.track_id != b.track_id) return a.track_id < b.track_id;
    return a.timestamp_s < b.timestamp_s;
  });
  std::vector<Track> tracks;
  for (auto& row : sorted) {
    if (tracks.empty() || tracks.back().scene_id != row.scene_id ||
        tracks.back().track_id != row.track_id) {
      tracks.push_back(Track{row.scene_id, row.track_id, {}});
    }
    tracks.back().rows.push_back(std::move(row));
  }
  return tracks;
}

TrackType track_type_from_commonroad(std::string_view obstacle_type) {
  if (obstacle_type == "bicycle") return TrackType::kCyclist;
  if (obstacle_type == "taxi") return TrackType::kCar;
  // "cyclist" and "other" are track names, not CommonRoad obstacle types.
  if (obstacle_type == "cyclist" || obstacle_type == "other") return TrackType::kOther;
  return track_type_from_string(obstacle_type).value_or(TrackType::kOther);
}

std::vector<TrackRow> tracks_from_commonroad(const CommonRoadScenario& scenario) {
  std::vector<TrackRow> rows;
  for (const auto& obstacle : scenario.obstacles) {
    const TrackType type = track_type_from_commonroad(obstacle.type);
    for (const auto& s : obstacle.states) {
      rows.push_back(TrackRow{scenario.benchmark_id, obstacle.id,
                              static_cast<double>(s.time_step) * scenario.time_step_s, type, s.x_m,
                              s.y_m, s.orientation_rad, s.velocity_mps, obstacle.length_m,
                              obstacle.width_m});
    }
  }
  return rows;
}

}  // namespace cooperrisk::io
