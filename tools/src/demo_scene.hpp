#pragma once
// A small, fixed intersection scene expressed as one message of every type: what
// `cooperrisk demo` sends over every bus until the pipeline stages exist. The
// values are geometrically consistent (detections are the ground-truth boxes seen
// from each agent's sensor, the risk map is the sum of Gaussian bumps around the
// objects) but computed here, not by the pipeline's algorithms.

#include "cooperrisk/msg/messages.hpp"

namespace cooperrisk::tools {

struct DemoScene {
  msg::Clock clock;
  msg::GroundTruth ground_truth;
  std::vector<msg::AgentInfo> agents;            ///< cav1, cav2, rsu1, rsu2
  std::vector<msg::DetectionFrame> detections;   ///< one per agent
  msg::FusedObjects fused;                       ///< for ego cav1
  msg::PredictionSet predictions;
  msg::RiskMap risk_map;                         ///< 282 x 160 x 7 float cells (1.26 MB)
  msg::Plan plan;
  msg::Status status;
};

/// The scene at simulation time `t_s` (objects move at constant velocity).
[[nodiscard]] DemoScene make_demo_scene(double t_s);

}  // namespace cooperrisk::tools
