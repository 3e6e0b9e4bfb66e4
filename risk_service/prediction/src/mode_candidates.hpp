#pragma once
// Internal: the candidate modes of one object from the map (lane paths x speed
// profiles, crosswalk walks, staying), each with its world trajectory and logit.

#include <vector>

#include "cooperrisk/map/lane_graph.hpp"
#include "cooperrisk/prediction/map_predictor.hpp"
#include "object_state.hpp"

namespace cooperrisk::prediction::detail {

struct Candidate {
  WorldTrajectory trajectory{};
  /// log(prior) - E / temperature (map_predictor.hpp).
  double logit = 0.0;
  const MotionUncertainty* uncertainty = nullptr;
};

/// A standing object: every step at `state`'s position and heading, speed 0.
[[nodiscard]] WorldTrajectory standing_trajectory(const ObjectState& state);

/// Lane-following candidates of a vehicle or cyclist; empty when it matches no lane.
[[nodiscard]] std::vector<Candidate> lane_candidates(const ObjectState& state,
                                                     const map::LaneGraph& graph,
                                                     const MapConfig& config);

/// Crosswalk and stay candidates of a pedestrian; empty when it is at no crosswalk.
[[nodiscard]] std::vector<Candidate> crosswalk_candidates(const ObjectState& state,
                                                          const map::LaneGraph& graph,
                                                          const MapConfig& config);

}  // namespace cooperrisk::prediction::detail
