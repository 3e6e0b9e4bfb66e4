#pragma once
// Configuration of late fusion (fuse(), late_fusion.hpp): which agents are fused, which
// detections survive, how stale frames are moved to the fusion tick and how duplicates
// are merged. Defaults follow REFERENCE.md section 1 (communication range 50 m, the
// paper's evaluation range) and OpenCOOD's late-fusion post-processing (score 0.20,
// NMS IoU 0.15).
//
// Config protocol: core/config.hpp (member initializers are the only defaults; the app
// layer loads YAML into this struct, this library never reads YAML).

#include <optional>
#include <string>

namespace cooperrisk::fusion {

/// Axis-aligned rectangle in the ego frame (x forward, y left) [m]; a detection is kept
/// when its box centre lies inside, bounds included. The default is the paper's
/// evaluation range (REFERENCE section 1), which is also the ground truth's crop.
struct EvaluationRange {
  double min_x_m = -70.4;
  double max_x_m = 70.4;
  double min_y_m = -40.0;
  double max_y_m = 40.0;

  template <class V>
  void visit_config(V& v) {
    v("min_x_m", min_x_m, "ego frame, rear bound of box centres [m]");
    v("max_x_m", max_x_m, "ego frame, front bound of box centres [m]");
    v("min_y_m", min_y_m, "ego frame, right bound of box centres [m]");
    v("max_y_m", max_y_m, "ego frame, left bound of box centres [m]");
  }
};

/// Largest plausible object: a longer, wider or taller box is a detector artefact (a
/// merged cluster, a wall) and is dropped before NMS, where it would otherwise suppress
/// every real object under it. 20 m covers an articulated bus (18 m) and an EU
/// truck-trailer (18.75 m); 4 m covers every road vehicle (2.55 m legal width) with
/// room for fitting errors; 5 m covers trucks and buses (about 4.3 m).
struct OversizeLimits {
  double max_length_m = 20.0;
  double max_width_m = 4.0;
  double max_height_m = 5.0;

  template <class V>
  void visit_config(V& v) {
    v("max_length_m", max_length_m, "longer boxes are dropped [m]");
    v("max_width_m", max_width_m, "wider boxes are dropped [m]");
    v("max_height_m", max_height_m, "taller boxes are dropped [m]");
  }
};

/// The ego vehicle's own body in its frame (centred on the origin, x forward): other
/// agents see the ego too, and their boxes of it are not objects around the ego (they
/// would put the ego's own risk on top of it and count as false positives).
struct EgoFootprint {
  double length_m = 4.8;
  double width_m = 1.85;
  /// A detected box whose centre is within the body grown by this on every side is the
  /// ego [m], >= 0 (pose noise and detection error move the others' boxes of it).
  double margin_m = 0.75;

  template <class V>
  void visit_config(V& v) {
    v("length_m", length_m, "ego body length [m]");
    v("width_m", width_m, "ego body width [m]");
    v("margin_m", margin_m, "box centres within the body grown by this are the ego [m]");
  }
};

/// Settings of fuse().
struct FusionConfig {
  /// Agents whose sensor is horizontally farther than this from the ego are not fused
  /// (the ego's own frame always is) [m], > 0.
  double communication_range_m = 50.0;
  /// Detections with a lower score are dropped, in [0, 1].
  double score_threshold = 0.20;
  /// NMS suppresses a box whose BEV IoU with a kept, higher-ranked box exceeds this,
  /// in (0, 1].
  double nms_iou_threshold = 0.15;
  EvaluationRange evaluation_range;
  OversizeLimits oversize;
  EgoFootprint ego_footprint;
  /// Latency compensation: move detections of frames captured before the fusion tick
  /// by their velocity times the age.
  bool propagate_stale = true;
  /// The age used for that move is capped here, so that a frame delayed far beyond the
  /// link's normal latency is not extrapolated into nonsense [s], in [0, 10].
  double max_propagation_s = 1.0;

  template <class V>
  void visit_config(V& v) {
    v("communication_range_m", communication_range_m,
      "agents farther than this from the ego (horizontally) are not fused [m]");
    v("score_threshold", score_threshold, "detections with a lower score are dropped, 0-1");
    v("nms_iou_threshold", nms_iou_threshold,
      "NMS suppresses boxes overlapping a better one by more than this BEV IoU, (0, 1]");
    v("evaluation_range", evaluation_range, "ego-frame crop of box centres");
    v("oversize", oversize, "implausibly large boxes are dropped");
    v("ego_footprint", ego_footprint, "boxes of the ego itself (seen by others) are dropped");
    v("propagate_stale", propagate_stale,
      "move detections of older frames to the fusion tick (latency compensation)");
    v("max_propagation_s", max_propagation_s, "cap on the age used for that move [s]");
  }
};

/// The first problem with `config` as "fusion.<key> = <value>, expected <range>", or
/// nullopt when the config is usable.
[[nodiscard]] std::optional<std::string> validate(const FusionConfig& config);

}  // namespace cooperrisk::fusion
