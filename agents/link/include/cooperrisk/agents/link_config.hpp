#pragma once
// Configuration of one agent's V2X link (V2xLink, v2x_link.hpp): latency (fixed part,
// jitter, payload over bandwidth, processing), frame loss and the noise on the shared
// pose. The model follows /work/shared/REFERENCE.md §6 (CoAlign-style pose noise, a
// fresh draw per frame; delay fixed, or uniform(0, d) + payload/bandwidth + processing).
//
// Config protocol: core/config.hpp (member initializers are the only defaults; the app
// layer loads YAML into this struct, this library never reads YAML). Angles are degrees
// because people write them in YAML; the link converts once.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace cooperrisk::agents {

/// Distribution of the random part of the latency, drawn afresh for every frame.
enum class JitterKind : std::uint8_t {
  kNone,             ///< no random part
  kUniform,          ///< uniform(0, jitter.max_s): REFERENCE §6's composite model
  kNormalTruncated,  ///< N(jitter.mean_s, jitter.stddev_s) truncated to [0, inf)
  kExponential,      ///< exponential with mean jitter.mean_s (queueing-like tail)
};
constexpr auto enum_names(JitterKind /*unused*/) {
  return std::array{std::pair{JitterKind::kNone, std::string_view("none")},
                    std::pair{JitterKind::kUniform, std::string_view("uniform")},
                    std::pair{JitterKind::kNormalTruncated, std::string_view("normal_truncated")},
                    std::pair{JitterKind::kExponential, std::string_view("exponential")}};
}

/// What happens when a frame's latency draw would make it overtake an earlier frame.
enum class DeliveryOrder : std::uint8_t {
  /// One queue per link (the default): a frame is never delivered before the frame
  /// submitted ahead of it; its delivery time is raised to that frame's if needed. The
  /// receiver sees capture stamps in submission order, as from one DDS writer.
  kFifo,
  /// Every frame keeps its own delivery time, so with jitter larger than the frame
  /// period a later capture can arrive first (independent packets on several paths).
  kAllowReordering,
};
constexpr auto enum_names(DeliveryOrder /*unused*/) {
  return std::array{std::pair{DeliveryOrder::kFifo, std::string_view("fifo")},
                    std::pair{DeliveryOrder::kAllowReordering, std::string_view("reorder")}};
}

/// Parameters of the random latency part; which ones apply depends on `kind`.
struct JitterConfig {
  JitterKind kind = JitterKind::kNone;
  /// kUniform: upper bound d of uniform(0, d) [s], >= 0.
  double max_s = 0.0;
  /// kNormalTruncated: mean before truncation [s], >= 0 (so at least half the mass
  /// survives the truncation); kExponential: the mean [s], >= 0.
  double mean_s = 0.0;
  /// kNormalTruncated: standard deviation before truncation [s], >= 0.
  double stddev_s = 0.0;

  template <class V>
  void visit_config(V& v) {
    v("kind", kind, "none, uniform, normal_truncated or exponential");
    v("max_s", max_s, "uniform: upper bound d of uniform(0, d) [s]");
    v("mean_s", mean_s, "normal_truncated: mean before truncation; exponential: mean [s]");
    v("stddev_s", stddev_s, "normal_truncated: standard deviation before truncation [s]");
  }
};

/// Settings of one agent's link. The defaults are the mildest setting of the paper's
/// sweep (REFERENCE §1: delay 100-500 ms, position sigma 0.2-1.0 m, heading sigma
/// 0.2-1.0 deg) without loss; the ego CAV uses perfect() for its own detections.
struct LinkConfig {
  /// Fixed one-way latency from capture to delivery [s], in [0, 60].
  double latency_fixed_s = 0.1;
  JitterConfig jitter;
  /// Channel bandwidth for the transmission term payload / bandwidth [bit/s], > 0.
  /// Empty: no transmission term.
  std::optional<double> bandwidth_bps;
  /// Payload estimate for the transmission term: a fixed part (AgentInfo and the frame
  /// header) plus a part per detection [bytes].
  double payload_header_bytes = 256.0;
  double payload_bytes_per_detection = 96.0;
  /// Processing time on the sending agent added to every frame [s], >= 0.
  double processing_s = 0.0;
  /// Probability that a frame is lost, in [0, 1].
  double drop_probability = 0.0;
  /// Standard deviation of the noise on the shared x and y, each axis [m], >= 0.
  double position_noise_m = 0.2;
  /// Standard deviation of the noise on the shared yaw [deg], >= 0.
  double heading_noise_deg = 0.2;
  DeliveryOrder order = DeliveryOrder::kFifo;
  /// Seed of the link's random streams. Give every agent of a run its own seed (e.g.
  /// run seed + agent index) so that their noise is independent.
  std::uint64_t seed = 1;

  /// No latency, no loss, no noise: frames pass through unchanged (the ego's own data).
  [[nodiscard]] static LinkConfig perfect();

  template <class V>
  void visit_config(V& v) {
    v("latency_fixed_s", latency_fixed_s, "fixed one-way latency, capture to delivery [s]");
    v("jitter", jitter, "random latency part, drawn per frame");
    v("bandwidth_bps", bandwidth_bps, "bandwidth for payload / bandwidth [bit/s]; null = none");
    v("payload_header_bytes", payload_header_bytes, "payload estimate: fixed part [bytes]");
    v("payload_bytes_per_detection", payload_bytes_per_detection,
      "payload estimate: per detection [bytes]");
    v("processing_s", processing_s, "processing time added to every frame [s]");
    v("drop_probability", drop_probability, "probability that a frame is lost, 0-1");
    v("position_noise_m", position_noise_m, "std dev of the shared pose's x and y noise [m]");
    v("heading_noise_deg", heading_noise_deg, "std dev of the shared pose's yaw noise [deg]");
    v("order", order, "fifo (never overtake) or reorder (independent delivery times)");
    v("seed", seed, "seed of the link's random streams");
  }
};

/// The first problem with `config` as "link.<key> = <value>, expected <range>", or
/// nullopt when the config is usable.
[[nodiscard]] std::optional<std::string> validate(const LinkConfig& config);

}  // namespace cooperrisk::agents
