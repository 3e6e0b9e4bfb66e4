#pragma once
// The predicted modes of a msg::PredictionSet checked and turned into time tracks that
// the query API and the maps can sample at any t: one ModeTrack per (object, mode) with
// weight > 0, starting at t = 0.
//
// t = 0: the predictors' steps start at 0.5 s, so the current state of a mode is its
// first step moved back along that step's heading at that step's speed (constant
// velocity over the first step) with an isotropic sigma of current_sigma_m (a fused
// track's accuracy; the first step's sigma already contains 0.5 s of forecast error).
// A mode whose first step is at t_s = 0 is used as given.
//
// Between steps everything is linear in t: mean, covariance (a convex combination of
// positive definite matrices stays positive definite, unlike interpolated rho),
// speed, and heading along the shorter arc. Outside [0, last step] the track holds its
// end state. Pure functions; a ModeTrack is immutable.

#include <cstdint>
#include <string>
#include <vector>

#include "cooperrisk/msg/prediction_set.hpp"
#include "cooperrisk/risk/risk_field.hpp"

namespace cooperrisk::risk {

struct TrackStep {
  double t_s = 0.0;
  GaussianParticipant state;
};

struct ModeTrack {
  std::uint32_t track_id = 0;
  int object_index = 0;          ///< index in PredictionSet::objects
  int mode_index = 0;            ///< index in ObjectPrediction::modes
  double weight = 0.0;           ///< in (0, 1]
  std::vector<TrackStep> steps;  ///< ascending t_s, steps.front().t_s == 0

  /// The participant's Gaussian at `t_s` (interpolated, held outside the steps).
  [[nodiscard]] GaussianParticipant at(double t_s) const;
};

/// The usable modes and one message per rejected object.
struct ModeTracks {
  std::vector<ModeTrack> modes;
  /// "object <track_id> (index <i>) mode <j> step <k>: <field> = <value>, expected ...".
  /// A rejected object contributes nothing (its remaining modes' weights would no longer
  /// mean what the predictor meant); the other objects are kept.
  std::vector<std::string> rejected;
};

/// Checks every object of `set` (finite fields, sigma > 0, |rho| < 1, weight in [0, 1],
/// t_s >= 0 and strictly ascending, at least one step per mode) and builds the tracks
/// of the accepted ones; masses by class from `config.masses`.
[[nodiscard]] ModeTracks make_mode_tracks(const msg::PredictionSet& set,
                                          const RiskFieldConfig& config);

}  // namespace cooperrisk::risk
