#pragma once
// Configuration of the risk field (paper Eq. 4-9), its expectation over a predicted
// Gaussian, and the risk maps (Eq. 10). The paper gives no values for c0..c4; the
// defaults below are chosen inside the starting ranges of REFERENCE.md section 2 and the
// reasoning is given next to each one (README.md has the table).
//
// Config protocol: core/config.hpp (member initializers are the only defaults; the app
// layer loads YAML into these structs, this library never reads YAML).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cooperrisk::risk {

/// Which party's Delta-v measures the severity (Eq. 5).
enum class SeverityForm : std::uint8_t {
  /// The paper as written: m_A / (m_A + m_B) * |v_A - v_B| with A = ego. In a perfectly
  /// plastic collision that is the velocity change of the *other* party B.
  kPaper,
  /// m_B / (m_A + m_B) * |v_A - v_B|: the ego's own velocity change (nuPlan's collision
  /// Delta-v), so a truck is more dangerous to the ego than a pedestrian.
  kEgoDeltaV,
};
constexpr auto enum_names(SeverityForm /*unused*/) {
  return std::array{std::pair{SeverityForm::kPaper, std::string_view("paper")},
                    std::pair{SeverityForm::kEgoDeltaV, std::string_view("ego_delta_v")}};
}

/// How the exposure offsets (Delta-s, Delta-l) are formed (Eq. 6-9).
enum class ExposureForm : std::uint8_t {
  /// The paper as written: (s*, l*) = R(phi)^T (s, l) and (s0*, l0*) = R(phi0)^T (s0, l0),
  /// each position rotated about the frame origin by its own heading; Delta = difference.
  /// When phi != phi0 the field's peak is NOT at the object but at its position rotated
  /// about the origin by phi - phi0, and the field depends on where the origin is.
  kPaper,
  /// Delta = R(phi0)^T (ego - object): the offset in the object's own frame. Peaks at the
  /// object and is invariant to the choice of frame origin.
  kObjectFrame,
};
constexpr auto enum_names(ExposureForm /*unused*/) {
  return std::array{std::pair{ExposureForm::kPaper, std::string_view("paper")},
                    std::pair{ExposureForm::kObjectFrame, std::string_view("object_frame")}};
}

/// How E[V] over a Gaussian object position is computed.
enum class ExpectationMethod : std::uint8_t {
  kExact,  ///< the 1-D integral of REFERENCE section 2 by Gauss-Legendre (1e-4 relative)
  kFast,   ///< 3 x 3 Gauss-Hermite (9 evaluations of V; 1 % only away from the centre)
};
constexpr auto enum_names(ExpectationMethod /*unused*/) {
  return std::array{std::pair{ExpectationMethod::kExact, std::string_view("exact")},
                    std::pair{ExpectationMethod::kFast, std::string_view("fast")}};
}

/// Masses per object class [kg]: SUMO's vehicle-type defaults (REFERENCE section 2).
/// kUnknown objects are given the car mass (the most common class on the road).
struct MassConfig {
  double car_kg = 1500.0;
  double truck_kg = 4500.0;
  double bus_kg = 12000.0;
  double motorcycle_kg = 200.0;
  double cyclist_kg = 85.0;  ///< bicycle + rider
  double pedestrian_kg = 70.0;

  template <class V>
  void visit_config(V& v) {
    v("car_kg", car_kg, "car (and unknown class) [kg]");
    v("truck_kg", truck_kg, "truck [kg]");
    v("bus_kg", bus_kg, "bus [kg]");
    v("motorcycle_kg", motorcycle_kg, "motorcycle [kg]");
    v("cyclist_kg", cyclist_kg, "bicycle + rider [kg]");
    v("pedestrian_kg", pedestrian_kg, "pedestrian [kg]");
  }
};

/// Parameters of V = (c0 dv^2 + c1) / sqrt(c2 (ds / e^{c3 dv})^2 + c4 dl^2 + eps^2).
struct RiskFieldConfig {
  /// Severity gain [s^2/m^2 in risk units]. Only the ratio c1/c0 shapes the field; c0 = 1
  /// makes a risk unit "one (m/s)^2 of Delta-v at 1 m".
  double c0 = 1.0;
  /// Severity floor [m^2/s^2]. c1/c0 = 9 (range 4-25): an object at rest relative to the
  /// ego weighs like a 3 m/s Delta-v impact, about the onset of vehicle damage.
  double c1 = 9.0;
  /// Longitudinal exposure weight [-]; c2 = 1 keeps z (the scaled offset) in metres.
  double c2 = 1.0;
  /// Longitudinal stretch by Delta-v [s/m] (range 0.05-0.15): 0.1 stretches the field
  /// e^1 = 2.7 times along s at Delta-v = 10 m/s (the distance covered in ~1 s more).
  double c3 = 0.1;
  /// Lateral exposure weight [-]. c4/c2 = 6.25 (range 4-9): 1 m of lateral offset counts
  /// as 2.5 m longitudinal, so half a lane (1.75 m) is worth a car length (4.4 m).
  double c4 = 6.25;
  /// Softening eps inside the square root [m of z]: bounds the peak at (c0 dv^2 + c1) /
  /// eps. 1 m ~ half a car width: inside that distance the point model is meaningless.
  double softening_m = 1.0;
  MassConfig masses;
  /// Mass of the ego (m_A) [kg]: the ego is a CAV, a car.
  double ego_mass_kg = 1500.0;
  SeverityForm severity = SeverityForm::kPaper;
  /// Object frame by default: the paper's form misplaces the risk of every object that
  /// does not head like the ego, and a planner steering by it drives into objects
  /// (docs/decisions/0006-object-frame-exposure.md: CR 0.115 -> 0.28 with it).
  ExposureForm exposure = ExposureForm::kObjectFrame;
  /// Method of the expectation for the query API and for the maps' near zone. Fast by
  /// default: the planner evaluates it thousands of times per cycle. Its error is below
  /// 1 % "away from the source": where the scaled offset |z| >= 6 sqrt(lambda_max(S_z) +
  /// eps^2); nearer it can be off by a factor 2 (README.md, accuracy): use exact there.
  ExpectationMethod expectation = ExpectationMethod::kFast;
  /// Gauss-Legendre nodes of the exact method, in [4, 256]. 24 reach only 1e-4 relative
  /// (worst case over offsets 0-80 m, sigmas 0.05-6 m); 32 reach 6e-6, a margin of 16 on
  /// the 1e-4 target for a third more work (risk_expectation_test).
  int exact_nodes = 32;
  /// Position standard deviation of an object at t = 0 [m], > 0: the predicted steps
  /// start at 0.5 s, so the current state is extrapolated back from the first step and
  /// given the accuracy of a fused track (REFERENCE section 1: 0.2-1.0 m noise).
  double current_sigma_m = 0.3;

  template <class V>
  void visit_config(V& v) {
    v("c0", c0, "severity gain: V numerator c0 dv^2 + c1");
    v("c1", c1, "severity floor [m^2/s^2]");
    v("c2", c2, "longitudinal exposure weight");
    v("c3", c3, "longitudinal stretch by delta-v [s/m]");
    v("c4", c4, "lateral exposure weight");
    v("softening_m", softening_m, "softening eps inside the square root [m]");
    v("masses", masses, "mass per object class [kg]");
    v("ego_mass_kg", ego_mass_kg, "ego mass m_A [kg]");
    v("severity", severity, "paper (m_A/(m_A+m_B)) or ego_delta_v (m_B/(m_A+m_B))");
    v("exposure", exposure, "paper (each position rotated by its heading) or object_frame");
    v("expectation", expectation, "exact (1-D integral) or fast (3x3 Gauss-Hermite)");
    v("exact_nodes", exact_nodes, "Gauss-Legendre nodes of the exact expectation");
    v("current_sigma_m", current_sigma_m, "position sigma of an object at t = 0 [m]");
  }
};

/// Cell encoding of a published map.
enum class MapEncoding : std::uint8_t {
  kFloat32,  ///< msg::RiskMap::cells_f32
  kUint16,   ///< cells_u16 with scale = max / 65535 (error <= scale / 2)
};
constexpr auto enum_names(MapEncoding /*unused*/) {
  return std::array{std::pair{MapEncoding::kFloat32, std::string_view("float32")},
                    std::pair{MapEncoding::kUint16, std::string_view("uint16")}};
}

/// Grid, steps and speed/accuracy trade-off of the risk maps (Eq. 10).
struct RiskMapConfig {
  /// Lower-left corner of the grid in the ego frame [m] (REFERENCE section 1 range).
  double origin_x_m = -70.4;
  double origin_y_m = -40.0;
  double cell_size_m = 0.5;
  /// 282 x 160 covers x in [-70.4, 70.6), y in [-40, 40) at 0.5 m.
  std::uint32_t cols = 282;
  std::uint32_t rows = 160;
  /// Map times after the prediction stamp [s], ascending, >= 0; 0 = current positions.
  std::vector<double> step_times_s = {0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  MapEncoding encoding = MapEncoding::kFloat32;
  /// Truncation fraction tau in [0, 1): a mode's contribution to a cell is skipped (or,
  /// closer in, taken at the mean instead of the full expectation) only where that
  /// provably changes it by at most tau times the mode's peak w (c0 dv^2 + c1) / eps.
  /// 0 = the untruncated map. 3e-3: skipping starts at |z| ~ eps / tau = 330 m, beyond
  /// the default grid, because V decays only as 1/r and the dropped tails of hundreds of
  /// modes add up (tau = 1e-2 already costs 9 % of the map maximum on the 60 x 6 scene,
  /// 3e-3 costs 0.2 %); the speed comes from the cheap mean-value zone (README.md).
  double truncation_fraction = 3e-3;
  /// Threads that fill the map (the caller's thread is one of them), in [1, 64].
  int threads = 2;

  template <class V>
  void visit_config(V& v) {
    v("origin_x_m", origin_x_m, "grid lower-left x, ego frame [m]");
    v("origin_y_m", origin_y_m, "grid lower-left y, ego frame [m]");
    v("cell_size_m", cell_size_m, "cell edge [m]");
    v("cols", cols, "cells along x");
    v("rows", rows, "cells along y");
    v("step_times_s", step_times_s, "map times after the prediction stamp [s]");
    v("encoding", encoding, "float32 or uint16 (scale = max / 65535)");
    v("truncation_fraction", truncation_fraction,
      "per-mode error bound as a fraction of the mode's peak; 0 = no truncation");
    v("threads", threads, "threads that fill the map, the caller's included");
  }
};

/// The first problem as "risk.<key> = <value>, expected <range>", or nullopt.
[[nodiscard]] std::optional<std::string> validate(const RiskFieldConfig& config);
/// The first problem as "risk_map.<key> = <value>, expected <range>", or nullopt.
[[nodiscard]] std::optional<std::string> validate(const RiskMapConfig& config);

}  // namespace cooperrisk::risk
