// CommonRoad scenario -> recorded tracks -> track replay.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "cooperrisk/io/tracks_csv.hpp"
#include "replay_track_source.hpp"

namespace cooperrisk::sim {

ReplayResult make_commonroad_replay(const io::CommonRoadScenario& scenario,
                                    map::LaneGraph lane_graph,
                                    const CommonRoadReplayConfig& config) {
  if (!(scenario.time_step_s > 0.0) || !std::isfinite(scenario.time_step_s)) {
    return {nullptr,
            "scenario " + scenario.benchmark_id + ": time_step_s must be > 0, got " +
                std::to_string(scenario.time_step_s),
            {}};
  }
  std::vector<detail::ReplayTrack> tracks;
  tracks.reserve(scenario.obstacles.size());
  for (const auto& obstacle : scenario.obstacles) {
    const auto id = detail::to_object_id(obstacle.id);
    if (!id) {
      return {nullptr,
              "obstacle " + std::to_string(obstacle.id) +
                  ": id does not fit an object id [0, 4294967295]",
              {}};
    }
    detail::ReplayTrack& track = tracks.emplace_back();
    track.object_id = *id;
    // One mapping of CommonRoad types for the whole project (the io library's).
    track.object_class = io::to_object_class(io::track_type_from_commonroad(obstacle.type));
    track.length_m = obstacle.length_m;
    track.width_m = obstacle.width_m;
    track.samples.reserve(obstacle.states.size());
    for (const auto& s : obstacle.states) {
      track.samples.push_back({static_cast<double>(s.time_step) * scenario.time_step_s, s.x_m,
                               s.y_m, s.orientation_rad, s.velocity_mps});
    }
  }
  return detail::make_track_replay(std::move(tracks), std::move(lane_graph), config.agents,
                                   {"obstacle", "scenario " + scenario.benchmark_id});
}

}  // namespace cooperrisk::sim
