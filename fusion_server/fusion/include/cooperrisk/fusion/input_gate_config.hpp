#pragma once
// Configuration of the input gate (InputGate, input_gate.hpp): what the fusion server
// refuses from an agent, as a whole frame or as a single detection.
//
// Config protocol: core/config.hpp (member initializers are the only defaults; the app
// layer loads YAML into this struct, this library never reads YAML).

#include <cstddef>
#include <optional>
#include <string>

namespace cooperrisk::fusion {

struct InputGateConfig {
  /// A frame captured longer ago than this (at arrival) is dropped [s], > 0. The
  /// paper's delay sweep ends at 500 ms; twice that is no longer "delayed" but lost.
  double max_age_s = 1.0;
  /// A frame captured later than now + this is dropped: clock skew allowance [s], >= 0.
  double max_future_s = 0.05;
  /// Allowed box length, width and height [m], 0 < min < max. Smaller is a point, not an
  /// object; larger than any road vehicle with margin (fusion's own oversize limits are
  /// the tighter, plausibility check).
  double min_size_m = 0.2;
  double max_size_m = 25.0;
  /// Fastest plausible agent (implied by consecutive sensor positions) and object
  /// (a detection's velocity) [m/s], > 0: 70 m/s = 252 km/h.
  double max_speed_mps = 70.0;
  /// The agent-speed check first subtracts this from the position jump [m], >= 0, so
  /// that shared-pose noise (sigma up to 1 m per axis, REFERENCE section 6, i.e. about
  /// 1.4 m per axis between two frames) does not look like speed at 10 Hz.
  double pose_jump_allowance_m = 3.0;
  /// A detection whose centre is horizontally farther from the sensor than the
  /// agent's declared sensor_range_m plus this is dropped [m], >= 0. The margin lets a
  /// box whose near face is at the range edge keep its centre.
  double sensor_range_margin_m = 3.0;
  /// An agent whose last accepted frame arrived longer ago than this is inactive
  /// (active_frames() leaves it out) [s], > 0. Its sequence and position history are
  /// then forgotten, so a restarted agent (sequence back at 0) is accepted again.
  double agent_timeout_s = 1.0;
  /// Distinct agent ids tracked, >= 1. Frames and infos of further ids are refused
  /// (a bound on memory when a peer invents ids).
  std::size_t max_agents = 64;

  template <class V>
  void visit_config(V& v) {
    v("max_age_s", max_age_s, "frames captured longer ago than this are dropped [s]");
    v("max_future_s", max_future_s, "clock skew allowance for capture stamps [s]");
    v("min_size_m", min_size_m, "smallest allowed box length/width/height [m]");
    v("max_size_m", max_size_m, "largest allowed box length/width/height [m]");
    v("max_speed_mps", max_speed_mps, "fastest plausible agent and object [m/s]");
    v("pose_jump_allowance_m", pose_jump_allowance_m,
      "pose-noise allowance subtracted from an agent's position jump [m]");
    v("sensor_range_margin_m", sensor_range_margin_m,
      "detections beyond the declared sensor range plus this are dropped [m]");
    v("agent_timeout_s", agent_timeout_s, "agents silent for longer are inactive [s]");
    v("max_agents", max_agents, "distinct agent ids tracked");
  }
};

/// The first problem with `config` as "input_gate.<key> = <value>, expected <range>",
/// or nullopt when the config is usable.
[[nodiscard]] std::optional<std::string> validate(const InputGateConfig& config);

}  // namespace cooperrisk::fusion
