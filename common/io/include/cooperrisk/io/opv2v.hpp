// Reader for OPV2V-layout cooperative-perception datasets (OPV2V, V2X-Real, V2XPnP):
//
//   <root>/<scenario>/<agent_id>/<frame>.yaml   poses and ground-truth boxes
//                                <frame>.pcd    LiDAR (ASCII, binary or binary_compressed)
//                             or <frame>.bin    LiDAR, float32 x,y,z,intensity rows
//
// <root> is one split (e.g. OPV2V's train/). Agent folders are integers: >= 0 a
// connected vehicle, < 0 infrastructure (roadside unit). Frames have 6-digit stems
// ("000069"), 10 Hz; every other file and folder is ignored.
//
// Frame and units: poses and boxes in the dataset's world frame, point clouds in the
// agent's LiDAR frame, converted to the convention the caller asks for (AxisConvention,
// see carla_transform.hpp; files are kCarla). Metres, radians (files: degrees), m/s.
// Errors: no function throws; messages name the file as <scenario>/<agent>/<file>, the
// field (e.g. "vehicles/1045/extent") and what was expected. Scenario loading skips bad
// frames and reports them. Point clouds are loaded one frame at a time, only on request.
// The YAML and PCD libraries stay in the .cpp files.
// Threading: free functions without shared state; safe to call concurrently.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cooperrisk/io/carla_transform.hpp"
#include "cooperrisk/io/commonroad.hpp"
#include "cooperrisk/msg/geometry.hpp"

namespace cooperrisk::io {

/// Recording rate of the datasets: consecutive frames of an agent are 0.1 s apart (the
/// stem is the simulator's frame counter and need not step by 1).
inline constexpr double kOpv2vFramePeriodS = 0.1;

/// The files of one frame, found by index_opv2v_dataset.
struct Opv2vFrameFiles {
  std::string stem;       ///< "000069"
  std::string yaml_path;  ///< full path of <stem>.yaml
  /// Full path of <stem>.pcd, else of <stem>.bin, else empty (no point cloud).
  std::string lidar_path;
};

struct Opv2vAgent {
  int id{0};
  bool is_infrastructure{false};  ///< id < 0
  std::string path;
  std::vector<Opv2vFrameFiles> frames;  ///< sorted by stem
};

struct Opv2vScenario {
  std::string name;
  std::string path;
  std::vector<Opv2vAgent> agents;  ///< sorted by id (infrastructure, < 0, first)
};

struct Opv2vDataset {
  std::string root;
  std::vector<Opv2vScenario> scenarios;  ///< sorted by name
};

/// Lists scenarios, agents and frames (directory listings only; no file is opened).
/// A folder of <root> without any integer-named sub-folder is not a scenario and is
/// ignored. Errors: <root> missing or not a directory, a listing failing, no scenario.
[[nodiscard]] ReadResult<Opv2vDataset> index_opv2v_dataset(const std::string& root);

/// Unit of the files' `speed` values. OPV2V's (OpenCDA) are km/h.
enum class SpeedUnit { kKilometresPerHour, kMetresPerSecond };

struct Opv2vLoadOptions {
  /// Convention of every pose, box and point returned.
  AxisConvention convention{AxisConvention::kRightHanded};
  /// False: skip the point cloud (Opv2vFrame::points stays empty; no LiDAR file needed).
  bool load_point_cloud{true};
  SpeedUnit speed_unit{SpeedUnit::kKilometresPerHour};
  /// load_opv2v_scenario_frames: how many skip messages to keep (the count is exact).
  std::size_t max_problems{20};
};

/// One LiDAR return in the agent's LiDAR frame [m]; intensity as in the file.
struct LidarPoint {
  float x{0.0F};
  float y{0.0F};
  float z{0.0F};
  float intensity{0.0F};
  bool operator==(const LidarPoint&) const = default;
};

struct Opv2vPointCloud {
  std::vector<LidarPoint> points;
  /// Rows dropped because a value was NaN or infinite (LiDAR "no return" rows).
  std::size_t dropped_points{0};
};

/// One entry of the frame's `vehicles` map, in the world frame.
struct Opv2vObject {
  std::int64_t id{0};
  /// obj_type as in the file; empty if absent (OPV2V has none: all are cars).
  std::string obj_type;
  /// From obj_type, case-insensitive: absent/car/vehicle/van -> kCar, truck, bus,
  /// pedestrian, cyclist/bicycle -> kCyclist, motorcycle/motorcyclist/scooter ->
  /// kMotorcycle, anything else -> kUnknown.
  msg::ObjectClass object_class{msg::ObjectClass::kCar};
  /// Centre = location + center (added in world axes, as the dataset tools do); full sizes
  /// = 2 * extent (x length, y width, z height); z at the box centre; yaw from angle.
  msg::Box3 box;
  /// The rest of `angle` (Box3 is upright).
  double roll_rad{0.0};
  double pitch_rad{0.0};
  /// Speed [m/s], >= 0 (the file's `speed` in Opv2vLoadOptions::speed_unit).
  double speed_mps{0.0};
};

struct Opv2vFrame {
  std::string scenario;
  int agent_id{0};
  bool is_infrastructure{false};
  std::string stem;
  AxisConvention convention{AxisConvention::kRightHanded};
  /// Pose of the LiDAR in the world (`lidar_pose`).
  msg::Pose3 lidar_pose;
  /// `true_ego_pose` (V2XPnP), else `true_ego_pos` (OPV2V), if present.
  std::optional<msg::Pose3> true_ego_pose;
  /// Sorted by id.
  std::vector<Opv2vObject> objects;
  /// In the LiDAR frame; empty unless Opv2vLoadOptions::load_point_cloud.
  Opv2vPointCloud point_cloud;
};

/// Loads one frame. Errors: unreadable or malformed YAML, a missing field, a list of the
/// wrong length, a non-number or non-finite number (YAML .nan/.inf), a negative extent or
/// speed, a non-integer vehicle id; with load_point_cloud also a missing, truncated or
/// unreadable point cloud.
[[nodiscard]] ReadResult<Opv2vFrame> load_opv2v_frame(const Opv2vScenario& scenario,
                                                      const Opv2vAgent& agent,
                                                      const Opv2vFrameFiles& files,
                                                      const Opv2vLoadOptions& options = {});

/// Reads a .pcd (through PCL; fields x, y, z, intensity required, any numeric type) or a
/// .bin (float32 rows of 16 bytes; another size is a "truncated point cloud"), chosen by
/// the extension, in the file's own (kCarla) convention. `display_name` prefixes errors.
[[nodiscard]] ReadResult<Opv2vPointCloud> read_opv2v_point_cloud(const std::string& path,
                                                                 const std::string& display_name);

/// Outcome of a scenario pass.
struct Opv2vLoadReport {
  std::size_t loaded_frames{0};
  std::size_t skipped_frames{0};
  /// The first Opv2vLoadOptions::max_problems messages of skipped frames.
  std::vector<std::string> problems;
};

/// Loads every frame of every agent, in (stem, agent id) order, one at a time, and hands
/// each to `sink` (which may keep or drop it: memory stays at one frame). A bad frame is
/// skipped and reported, the pass goes on.
Opv2vLoadReport visit_opv2v_scenario_frames(const Opv2vScenario& scenario,
                                            const Opv2vLoadOptions& options,
                                            const std::function<void(Opv2vFrame&&)>& sink);

/// visit_opv2v_scenario_frames collecting all frames (mind memory with point clouds).
struct Opv2vScenarioFrames {
  std::vector<Opv2vFrame> frames;
  Opv2vLoadReport report;
};
[[nodiscard]] Opv2vScenarioFrames load_opv2v_scenario_frames(const Opv2vScenario& scenario,
                                                             const Opv2vLoadOptions& options = {});

/// The frame's objects in its LiDAR frame, in the frame's convention: each object's full
/// pose (box centre, roll, pitch, yaw) is mapped by inv(T_lidar) and decomposed again
/// (matrix_to_pose); sizes, class, id and speed unchanged.
[[nodiscard]] std::vector<Opv2vObject> objects_in_lidar_frame(const Opv2vFrame& frame);

}  // namespace cooperrisk::io
