// Tests of the OPV2V-layout reader on fixtures written here in the documented format:
// YAML frames, .bin clouds, ASCII and binary .pcd clouds, and one broken file per error.
#include "cooperrisk/io/opv2v.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "temp_dir.hpp"

namespace cooperrisk::io {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTol = 1e-9;
constexpr const char* kScenario = "2021_08_16_22_26_54";

// Agent 641's LiDAR at (10, 20, 2), yaw 90 deg; vehicle 1045 at location (13, 25, 0.5) +
// center (0, 0, 0.7), half sizes (2.4, 1.0, 0.75), yaw 100 deg, 36 km/h; vehicle 7 is a
// pedestrian (V2X-Real style obj_type).
std::string frame_yaml(const std::string& lidar_pose = "[10, 20, 2, 0, 90, 0]",
                       const std::string& vehicle_1045_extra = "") {
  return "ego_speed: 18.5\n"
         "lidar_pose: " +
         lidar_pose +
         "\n"
         "true_ego_pose: [10.5, 20.0, 0.3, 1.0, 90.0, -2.0]\n"
         "plan_trajectory: [[1, 2, 3]]\n"
         "vehicles:\n"
         "  1045:\n"
         "    angle: [0.0, 100.0, 0.0]\n"
         "    center: [0.0, 0.0, 0.7]\n"
         "    extent: [2.4, 1.0, 0.75]\n"
         "    location: [13.0, 25.0, 0.5]\n"
         "    speed: 36.0\n" +
         vehicle_1045_extra +
         "  7:\n"
         "    obj_type: Pedestrian\n"
         "    angle: [0, -90, 0]\n"
         "    center: [0, 0, 0.9]\n"
         "    extent: [0.3, 0.3, 0.9]\n"
         "    location: [5.0, 18.0, 0.0]\n"
         "    speed: 3.6\n";
}

std::string floats_to_bytes(const std::vector<float>& v) {
  std::string bytes(v.size() * sizeof(float), '\0');
  std::memcpy(bytes.data(), v.data(), bytes.size());
  return bytes;
}

std::string pcd_header(std::size_t points, const std::string& data,
                       const std::string& fields = "x y z intensity") {
  const std::string n = std::to_string(points);
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields +
         "\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " + n +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n + "\nDATA " + data + "\n";
}

const float kNan = std::numeric_limits<float>::quiet_NaN();

// <root>/<scenario>/{641: 3 frames .pcd ascii/binary/.bin, 650: 1 frame, -1: RSU} plus
// files and folders the index must ignore.
struct Fixture {
  test::TempDir dir;
  std::string root;

  Fixture() {
    root = dir.mkdir("train");
    const std::string s = std::string("train/") + kScenario + "/";
    dir.write(s + "641/000068.yaml", frame_yaml());
    dir.write(s + "641/000068.pcd", pcd_header(3, "ascii") +
                                        "1 2 3 0.5\n"
                                        "-4.5 0.25 -1 0.75\n"
                                        "nan nan nan 0\n");
    dir.write(s + "641/000070.yaml", frame_yaml());
    dir.write(s + "641/000070.pcd",
              pcd_header(2, "binary") + floats_to_bytes({1, 2, 3, 0.5F, -4.5F, 0.25F, -1, 0.75F}));
    dir.write(s + "641/000072.yaml", frame_yaml());
    dir.write(s + "641/000072.bin",
              floats_to_bytes({1, 2, 3, 0.5F, kNan, 0, 0, 0, -4.5F, 0.25F, -1, 0.75F}));
    dir.write(s + "641/000068_camera0.png", "not an image");
    dir.write(s + "641/00070.yaml", "five digits: ignored");
    dir.write(s + "641/notes.txt", "ignored");
    // Agent 650 at the origin, yaw 0: sees the world axes (used for x1_to_x2).
    dir.write(s + "650/000068.yaml", frame_yaml("[0, 0, 2, 0, 0, 0]"));
    dir.write(s + "650/000068.bin", floats_to_bytes({1, 2, 3, 4}));
    dir.write(s + "-1/000068.yaml", frame_yaml("[0, 40, 5, 0, -90, 0]"));  // no cloud
    dir.write(s + "data_protocol.yaml", "ignored: true\n");
    dir.mkdir(s + "map");
    dir.write("train/README.txt", "not a scenario");
    dir.mkdir("train/extras/calib");  // no integer-named folder: not a scenario
  }

  [[nodiscard]] std::string agent_dir(const std::string& agent) const {
    return root + "/" + kScenario + "/" + agent;
  }

  // Replaces a file of the fixture, relative to the scenario folder.
  void put(const std::string& relative, const std::string& bytes) const {
    dir.write(std::string("train/") + kScenario + "/" + relative, bytes);
  }

  [[nodiscard]] Opv2vScenario scenario() const {
    auto index = index_opv2v_dataset(root);
    EXPECT_TRUE(index.ok()) << index.error;
    return index.ok() ? index.value->scenarios.at(0) : Opv2vScenario{};
  }
};

const Opv2vAgent& agent(const Opv2vScenario& s, int id) {
  for (const auto& a : s.agents) {
    if (a.id == id) return a;
  }
  ADD_FAILURE() << "no agent " << id;
  return s.agents.front();
}

ReadResult<Opv2vFrame> load(const Fixture& f, int agent_id, std::size_t frame_index,
                            Opv2vLoadOptions options = {}) {
  const auto s = f.scenario();
  const auto& a = agent(s, agent_id);
  return load_opv2v_frame(s, a, a.frames.at(frame_index), options);
}

std::string load_error(const Fixture& f, const std::string& yaml) {
  f.put("641/000068.yaml", yaml);
  const auto r = load(f, 641, 0);
  EXPECT_FALSE(r.ok());
  return r.error;
}

const std::string kSrc = std::string(kScenario) + "/641/000068.yaml: ";

TEST(Opv2vIndex, ListsScenariosAgentsAndFramesAndIgnoresTheRest) {
  Fixture f;
  const auto index = index_opv2v_dataset(f.root);
  ASSERT_TRUE(index.ok()) << index.error;
  ASSERT_EQ(index.value->scenarios.size(), 1u);
  const auto& s = index.value->scenarios[0];
  EXPECT_EQ(s.name, kScenario);
  ASSERT_EQ(s.agents.size(), 3u);
  EXPECT_EQ(s.agents[0].id, -1);
  EXPECT_TRUE(s.agents[0].is_infrastructure);
  EXPECT_EQ(s.agents[1].id, 641);
  EXPECT_FALSE(s.agents[1].is_infrastructure);
  EXPECT_EQ(s.agents[2].id, 650);
  const auto& frames = s.agents[1].frames;
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].stem, "000068");
  EXPECT_EQ(frames[1].stem, "000070");
  EXPECT_EQ(frames[2].stem, "000072");
  EXPECT_EQ(frames[0].lidar_path, f.agent_dir("641") + "/000068.pcd");
  EXPECT_EQ(frames[2].lidar_path, f.agent_dir("641") + "/000072.bin");
  EXPECT_EQ(frames[2].yaml_path, f.agent_dir("641") + "/000072.yaml");
  EXPECT_TRUE(s.agents[0].frames.at(0).lidar_path.empty());
}

TEST(Opv2vIndex, ErrorsNameTheRoot) {
  EXPECT_EQ(index_opv2v_dataset("/nonexistent/opv2v").error,
            "dataset root '/nonexistent/opv2v': missing or not a directory");
  test::TempDir dir;
  dir.write("train/x/readme.txt", "no agents");
  const std::string root = (dir.path() / "train").string();
  EXPECT_EQ(index_opv2v_dataset(root).error,
            "dataset root '" + root +
                "': no scenario folders (expected <root>/<scenario>/<agent_id>/, agent ids are "
                "integers)");
}

TEST(Opv2vFrame, NativeConventionKeepsTheFileNumbersInRadians) {
  Fixture f;
  Opv2vLoadOptions options;
  options.convention = AxisConvention::kCarla;
  const auto r = load(f, 641, 0, options);
  ASSERT_TRUE(r.ok()) << r.error;
  const Opv2vFrame& fr = *r.value;
  EXPECT_EQ(fr.scenario, kScenario);
  EXPECT_EQ(fr.agent_id, 641);
  EXPECT_EQ(fr.stem, "000068");
  EXPECT_EQ(fr.convention, AxisConvention::kCarla);
  EXPECT_EQ(fr.lidar_pose, (msg::Pose3{10, 20, 2, 0, 0, 90 * kDeg}));
  ASSERT_TRUE(fr.true_ego_pose.has_value());
  EXPECT_NEAR(fr.true_ego_pose->roll_rad, 1.0 * kDeg, kTol);
  EXPECT_NEAR(fr.true_ego_pose->yaw_rad, 90.0 * kDeg, kTol);
  EXPECT_NEAR(fr.true_ego_pose->pitch_rad, -2.0 * kDeg, kTol);

  ASSERT_EQ(fr.objects.size(), 2u);  // sorted by id
  const Opv2vObject& ped = fr.objects[0];
  EXPECT_EQ(ped.id, 7);
  EXPECT_EQ(ped.obj_type, "Pedestrian");
  EXPECT_EQ(ped.object_class, msg::ObjectClass::kPedestrian);
  EXPECT_NEAR(ped.speed_mps, 1.0, kTol);
  const Opv2vObject& car = fr.objects[1];
  EXPECT_EQ(car.id, 1045);
  EXPECT_EQ(car.obj_type, "");
  EXPECT_EQ(car.object_class, msg::ObjectClass::kCar);  // OPV2V: no obj_type
  EXPECT_NEAR(car.box.x_m, 13.0, kTol);
  EXPECT_NEAR(car.box.y_m, 25.0, kTol);
  EXPECT_NEAR(car.box.z_m, 1.2, kTol);  // location z + center z: the box centre
  EXPECT_NEAR(car.box.length_m, 4.8, kTol);
  EXPECT_NEAR(car.box.width_m, 2.0, kTol);
  EXPECT_NEAR(car.box.height_m, 1.5, kTol);
  EXPECT_NEAR(car.box.yaw_rad, 100 * kDeg, kTol);
  EXPECT_NEAR(car.speed_mps, 10.0, kTol);  // 36 km/h

  // ASCII PCD: the NaN row is dropped and counted.
  ASSERT_EQ(fr.point_cloud.points.size(), 2u);
  EXPECT_EQ(fr.point_cloud.points[0], (LidarPoint{1, 2, 3, 0.5F}));
  EXPECT_EQ(fr.point_cloud.points[1], (LidarPoint{-4.5F, 0.25F, -1, 0.75F}));
  EXPECT_EQ(fr.point_cloud.dropped_points, 1u);
}

TEST(Opv2vFrame, BoxInTheAgentFrameIsAtTheHandComputedPosition) {
  // Offset (3, 5, -0.8) from the LiDAR, which looks along world +y (yaw 90, pitch 0):
  // 5 m ahead, 3 m to the left, 0.8 m below; relative yaw 100 - 90 = 10 deg.
  Fixture f;
  Opv2vLoadOptions native;
  native.convention = AxisConvention::kCarla;
  const auto n = load(f, 641, 0, native);
  ASSERT_TRUE(n.ok()) << n.error;
  const auto local = objects_in_lidar_frame(*n.value);
  EXPECT_NEAR(local[1].box.x_m, 5.0, kTol);
  EXPECT_NEAR(local[1].box.y_m, -3.0, kTol);  // CARLA: y right, so left is negative
  EXPECT_NEAR(local[1].box.z_m, -0.8, kTol);
  EXPECT_NEAR(local[1].box.yaw_rad, 10 * kDeg, kTol);

  const auto rh = load(f, 641, 0);  // default: right-handed
  ASSERT_TRUE(rh.ok()) << rh.error;
  EXPECT_EQ(rh.value->convention, AxisConvention::kRightHanded);
  const auto rh_local = objects_in_lidar_frame(*rh.value);
  EXPECT_NEAR(rh_local[1].box.x_m, 5.0, kTol);
  EXPECT_NEAR(rh_local[1].box.y_m, 3.0, kTol);  // on the left: positive y
  EXPECT_NEAR(rh_local[1].box.z_m, -0.8, kTol);
  EXPECT_NEAR(rh_local[1].box.yaw_rad, -10 * kDeg, kTol);
}

TEST(Opv2vFrame, RightHandedConversionMirrorsPosesBoxesAndPoints) {
  Fixture f;
  const auto r = load(f, 641, 0);
  ASSERT_TRUE(r.ok()) << r.error;
  const Opv2vFrame& fr = *r.value;
  EXPECT_EQ(fr.lidar_pose, (msg::Pose3{10, -20, 2, 0, -0.0, -90 * kDeg}));
  EXPECT_NEAR(fr.true_ego_pose->roll_rad, 1.0 * kDeg, kTol);   // roll kept
  EXPECT_NEAR(fr.true_ego_pose->pitch_rad, 2.0 * kDeg, kTol);  // pitch negated
  EXPECT_NEAR(fr.true_ego_pose->yaw_rad, -90.0 * kDeg, kTol);  // yaw negated
  EXPECT_NEAR(fr.objects[1].box.y_m, -25.0, kTol);
  EXPECT_NEAR(fr.objects[1].box.yaw_rad, -100 * kDeg, kTol);
  EXPECT_NEAR(fr.objects[1].box.length_m, 4.8, kTol);
  // The point at CARLA y = +2 (2 m to the right) is at y = -2 (right in a y-left frame).
  EXPECT_EQ(fr.point_cloud.points[0], (LidarPoint{1, -2, 3, 0.5F}));
}

TEST(Opv2vFrame, TransformBetweenAgentsAgreesWithTheirBoxes) {
  Fixture f;
  for (const auto c : {AxisConvention::kCarla, AxisConvention::kRightHanded}) {
    Opv2vLoadOptions options;
    options.convention = c;
    const auto a = load(f, 641, 0, options);
    const auto b = load(f, 650, 0, options);
    ASSERT_TRUE(a.ok() && b.ok()) << a.error << b.error;
    const Transform3 a_to_b = x1_to_x2(a.value->lidar_pose, b.value->lidar_pose, c);
    const auto in_a = objects_in_lidar_frame(*a.value);
    const auto in_b = objects_in_lidar_frame(*b.value);
    for (std::size_t i = 0; i < in_a.size(); ++i) {
      const msg::Box3 moved = transform_box(a_to_b, in_a[i].box);
      EXPECT_NEAR(moved.x_m, in_b[i].box.x_m, 1e-9);
      EXPECT_NEAR(moved.y_m, in_b[i].box.y_m, 1e-9);
      EXPECT_NEAR(moved.z_m, in_b[i].box.z_m, 1e-9);
      EXPECT_NEAR(moved.yaw_rad, in_b[i].box.yaw_rad, 1e-9);
    }
    // Agent 650 sits at the world origin (z 2) with yaw 0: its frame is the world's.
    EXPECT_NEAR(in_b[1].box.x_m, 13.0, kTol);
    EXPECT_NEAR(in_b[1].box.y_m, c == AxisConvention::kCarla ? 25.0 : -25.0, kTol);
  }
}

TEST(Opv2vPointCloud, ReadsBinaryPcdAndBinAndDropsNanRows) {
  Fixture f;
  const auto binary_pcd = load(f, 641, 1);
  ASSERT_TRUE(binary_pcd.ok()) << binary_pcd.error;
  const std::vector<LidarPoint> expected = {{1, -2, 3, 0.5F}, {-4.5F, -0.25F, -1, 0.75F}};
  EXPECT_EQ(binary_pcd.value->point_cloud.points, expected);
  EXPECT_EQ(binary_pcd.value->point_cloud.dropped_points, 0u);
  const auto bin = load(f, 641, 2);
  ASSERT_TRUE(bin.ok()) << bin.error;
  EXPECT_EQ(bin.value->point_cloud.points, expected);
  EXPECT_EQ(bin.value->point_cloud.dropped_points, 1u);
}

// LZF with literal runs only (a control byte c < 32 copies the next c + 1 bytes), which is a
// valid LZF stream, so the compressed PCD can be written without a compressor.
std::string lzf_literals(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); i += 32) {
    const std::string chunk = raw.substr(i, 32);
    out += static_cast<char>(chunk.size() - 1);
    out += chunk;
  }
  return out;
}

TEST(Opv2vPointCloud, ReadsBinaryCompressedPcd) {
  Fixture f;
  // binary_compressed stores the fields one after the other: all x, all y, all z, all i.
  const std::string raw = floats_to_bytes({1, -4.5F, 2, 0.25F, 3, -1, 0.5F, 0.75F});
  const std::string packed = lzf_literals(raw);
  std::string sizes(8, '\0');
  const std::array<std::uint32_t, 2> words = {static_cast<std::uint32_t>(packed.size()),
                                              static_cast<std::uint32_t>(raw.size())};
  std::memcpy(sizes.data(), words.data(), sizes.size());
  f.put("641/000070.pcd", pcd_header(2, "binary_compressed") + sizes + packed);
  Opv2vLoadOptions native;
  native.convention = AxisConvention::kCarla;
  const auto r = load(f, 641, 1, native);
  ASSERT_TRUE(r.ok()) << r.error;
  const std::vector<LidarPoint> expected = {{1, 2, 3, 0.5F}, {-4.5F, 0.25F, -1, 0.75F}};
  EXPECT_EQ(r.value->point_cloud.points, expected);

  f.put("641/000070.pcd", pcd_header(2, "binary_compressed") + sizes + packed.substr(0, 10));
  const std::string src = std::string(kScenario) + "/641/000070.pcd: ";
  EXPECT_EQ(load(f, 641, 1).error, src +
                                       "truncated point cloud (10 bytes of compressed data, "
                                       "its size word says 33)");
  f.put("641/000070.pcd", pcd_header(3, "binary_compressed") + sizes + packed);
  EXPECT_EQ(load(f, 641, 1).error, src +
                                       "unreadable PCD file: compressed data unpacks to 32 "
                                       "bytes, the header declares 3 points of 16 bytes");
}

TEST(Opv2vPointCloud, BadCloudsAreErrorsNamingTheFile) {
  Fixture f;
  const std::string a = std::string(kScenario) + "/641/";
  f.put("641/000072.bin", floats_to_bytes({1, 2, 3, 4, 5}));  // 20 bytes
  EXPECT_EQ(load(f, 641, 2).error,
            a + "000072.bin: truncated point cloud (20 bytes is not a multiple of 16, the size of "
                "one float32 x,y,z,intensity row)");

  // PCL 1.13 itself crashes on this one; the reader's own header check rejects it first.
  f.put("641/000068.pcd", "this is not a point cloud\n");
  EXPECT_EQ(load(f, 641, 0).error, a + "000068.pcd: unreadable PCD file: unexpected header line "
                                       "starting with 'this' (not a PCD file?)");
  const std::string no_data = pcd_header(3, "ascii");
  f.put("641/000068.pcd", no_data.substr(0, no_data.find("DATA")));
  EXPECT_EQ(load(f, 641, 0).error,
            a + "000068.pcd: unreadable PCD file: no DATA line (not a PCD file?)");
  f.put("641/000068.pcd", "");
  EXPECT_EQ(load(f, 641, 0).error,
            a + "000068.pcd: unreadable PCD file: no DATA line (not a PCD file?)");

  f.put("641/000070.pcd", pcd_header(4, "binary") + floats_to_bytes({1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(load(f, 641, 1).error, a + "000070.pcd: truncated point cloud (24 bytes of point "
                                       "data, the header declares 4 points of 16 bytes)");
  f.put("641/000070.pcd", pcd_header(4, "ascii") + "1 2 3 4\n5 6 7 8\n");
  EXPECT_EQ(load(f, 641, 1).error, a + "000070.pcd: truncated point cloud (2 of the header's 4 "
                                       "points in the ASCII data)");
  // PCL alone would read "six" as 0.
  f.put("641/000070.pcd", pcd_header(2, "ascii") + "1 2 3 4\n5 six 7 8\n");
  EXPECT_EQ(load(f, 641, 1).error, a + "000070.pcd: unreadable PCD file: line 13: value 2 'six' "
                                       "is not a number of type F");
  f.put("641/000070.pcd", pcd_header(2, "ascii") + "1 2 3 4\n5 6 7\n");
  EXPECT_EQ(load(f, 641, 1).error,
            a + "000070.pcd: unreadable PCD file: line 13: 3 values, expected 4");
  // Found by fuzz_opv2v: a huge COUNT made the ASCII check allocate one column per count
  // (std::length_error out of the reader).
  f.put("641/000070.pcd", pcd_header(1, "ascii").replace(pcd_header(1, "ascii").find("COUNT 1"),
                                                          7, "COUNT 4294967296") +
                              "1 2 3 4\n");
  EXPECT_EQ(load(f, 641, 1).error, a + "000070.pcd: unreadable PCD file: field 'x' has an "
                                       "implausible COUNT 4294967296 (more than 65536)");
  f.put("641/000070.pcd",
        pcd_header(2, "ascii").replace(pcd_header(2, "ascii").find("WIDTH 2"), 7, "WIDTH 3"));
  EXPECT_EQ(load(f, 641, 1).error,
            a + "000070.pcd: unreadable PCD file: WIDTH x HEIGHT (3 x 1) differs from POINTS (2)");

  f.put("641/000068.pcd", pcd_header(1, "ascii", "x y z rgb") + "1 2 3 4\n");
  EXPECT_EQ(load(f, 641, 0).error, a + "000068.pcd: missing field 'intensity' (fields: x y z rgb)");

  // The RSU frame has no cloud at all.
  EXPECT_EQ(load(f, -1, 0).error, std::string(kScenario) +
                                      "/-1/000068.yaml: no point cloud beside it (expected "
                                      "000068.pcd or 000068.bin)");
  Opv2vLoadOptions no_cloud;
  no_cloud.load_point_cloud = false;
  const auto rsu = load(f, -1, 0, no_cloud);
  ASSERT_TRUE(rsu.ok()) << rsu.error;
  EXPECT_TRUE(rsu.value->is_infrastructure);
  EXPECT_TRUE(rsu.value->point_cloud.points.empty());

  EXPECT_EQ(read_opv2v_point_cloud("/x/cloud.ply", "cloud.ply").error,
            "cloud.ply: unknown point cloud format '.ply' (expected .pcd or .bin)");
}

TEST(Opv2vPointCloud, DamagedFilesGiveAnErrorOrACloudNeverACrash) {
  // Truncations (every 5th length) and random byte changes of the three cloud formats.
  test::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> files = {
      {"a.pcd", pcd_header(3, "ascii") + "1 2 3 0.5\n-4.5 0.25 -1 0.75\nnan nan nan 0\n"},
      {"b.pcd", pcd_header(2, "binary") + floats_to_bytes({1, 2, 3, 0.5F, -4.5F, 0.25F, -1, 0})},
      {"c.bin", floats_to_bytes({1, 2, 3, 0.5F, -4.5F, 0.25F, -1, 0})}};
  std::mt19937 rng(3);
  std::size_t errors = 0;
  for (const auto& [name, bytes] : files) {
    std::vector<std::string> variants;
    for (std::size_t n = 0; n < bytes.size(); n += 5) variants.push_back(bytes.substr(0, n));
    for (int i = 0; i < 25; ++i) {
      std::string v = bytes;
      v[rng() % v.size()] = static_cast<char>(rng() % 256);
      variants.push_back(v);
    }
    for (const auto& v : variants) {
      const std::string path = dir.write(name, v);
      const auto r = read_opv2v_point_cloud(path, name);
      if (!r.ok()) {
        ++errors;
        EXPECT_EQ(r.error.rfind(name + ": ", 0), 0u) << r.error;
      } else {
        EXPECT_LE(r.value->points.size(), 3u);
      }
    }
  }
  EXPECT_GT(errors, 0u);
}

TEST(Opv2vYamlErrors, MissingFieldsWrongListsAndNonFiniteNumbers) {
  Fixture f;
  const std::string pose6 = "expected a list of 6 numbers [x, y, z, roll, yaw, pitch], got ";
  EXPECT_EQ(load_error(f, "vehicles: {}\n"), kSrc + "missing field lidar_pose");
  EXPECT_EQ(load_error(f, frame_yaml("[1, 2, 3, 0, 90]")),
            kSrc + "lidar_pose: " + pose6 + "5 values");
  EXPECT_EQ(load_error(f, frame_yaml("{x: 1}")), kSrc + "lidar_pose: " + pose6 + "a map");
  EXPECT_EQ(load_error(f, frame_yaml("[1, 2, 3, 0, .nan, 0]")),
            kSrc + "lidar_pose[4] (yaw): \".nan\" is not a finite number");
  EXPECT_EQ(load_error(f, frame_yaml("[1, 2, -.inf, 0, 0, 0]")),
            kSrc + "lidar_pose[2] (z): \"-.inf\" is not a finite number");
  EXPECT_EQ(load_error(f, frame_yaml("[1, abc, 3, 0, 0, 0]")),
            kSrc + "lidar_pose[1] (y): \"abc\" is not a number");
  EXPECT_EQ(load_error(f, frame_yaml("[1, ~, 3, 0, 0, 0]")),
            kSrc + "lidar_pose[1] (y): expected a number, got null");
  EXPECT_EQ(load_error(f, "lidar_pose: [0, 0, 0, 0, 0, 0]\n"), kSrc + "missing field vehicles");
  EXPECT_EQ(load_error(f, "lidar_pose: [0, 0, 0, 0, 0, 0]\nvehicles: [1, 2]\n"),
            kSrc + "vehicles: expected a map {id: {...}}, got a list");
  EXPECT_EQ(load_error(f, "lidar_pose: [0, 0, 0, 0, 0, 0]\nvehicles: {car_3: {}}\n"),
            kSrc + "vehicles: key \"car_3\" is not an integer vehicle id");
  EXPECT_EQ(load_error(f, "lidar_pose: [0, 0, 0, 0, 0, 0]\nvehicles: {3: 5}\n"),
            kSrc + "vehicles/3: expected a map, got \"5\"");
  EXPECT_EQ(load_error(f, "[1, 2]\n"), kSrc + "expected a map at the top level, got a list");
  EXPECT_EQ(load_error(f, ""), kSrc + "expected a map at the top level, got null");
}

TEST(Opv2vYamlErrors, VehicleFieldsAreNamedWithTheirPath) {
  Fixture f;
  std::string y = frame_yaml();
  const auto replace = [](std::string s, const std::string& from, const std::string& to) {
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  EXPECT_EQ(load_error(f, replace(y, "    extent: [2.4, 1.0, 0.75]\n", "")),
            kSrc + "vehicles/1045: missing field extent");
  EXPECT_EQ(load_error(f, replace(y, "[2.4, 1.0, 0.75]", "[2.4, 1.0]")),
            kSrc + "vehicles/1045/extent: expected a list of 3 numbers [x, y, z], got 2 values");
  EXPECT_EQ(load_error(f, replace(y, "[2.4, 1.0, 0.75]", "[2.4, -1.0, 0.75]")),
            kSrc + "vehicles/1045/extent[1] (y): \"-1.0\" is negative, expected a half size >= 0");
  EXPECT_EQ(load_error(f, replace(y, "[0.0, 100.0, 0.0]", "[0.0, .NaN, 0.0]")),
            kSrc + "vehicles/1045/angle[1] (yaw): \".NaN\" is not a finite number");
  EXPECT_EQ(load_error(f, replace(y, "[13.0, 25.0, 0.5]", "13.0")),
            kSrc + "vehicles/1045/location: expected a list of 3 numbers [x, y, z], got \"13.0\"");
  EXPECT_EQ(load_error(f, replace(y, "    speed: 36.0\n", "")),
            kSrc + "vehicles/1045: missing field speed");
  EXPECT_EQ(load_error(f, replace(y, "speed: 36.0", "speed: fast")),
            kSrc + "vehicles/1045/speed: \"fast\" is not a number");
  EXPECT_EQ(load_error(f, replace(y, "speed: 36.0", "speed: -1")),
            kSrc + "vehicles/1045/speed: \"-1\" is negative, expected a speed >= 0");
  EXPECT_EQ(load_error(f, frame_yaml("[10, 20, 2, 0, 90, 0]", "    obj_type: [car]\n")),
            kSrc + "vehicles/1045/obj_type: expected a string, got a list");
}

TEST(Opv2vYamlErrors, SyntaxErrorNamesTheLineAndMissingFileThePath) {
  Fixture f;
  EXPECT_EQ(load_error(f, "lidar_pose: [1, 2\nvehicles: {}\n")
                .rfind(kSrc + "YAML syntax error at line ", 0),
            0u);
  const auto s = f.scenario();
  const auto& a = agent(s, 641);
  Opv2vFrameFiles gone = a.frames[0];
  gone.yaml_path += ".gone";
  EXPECT_EQ(load_opv2v_frame(s, a, gone).error,
            kSrc + "cannot open file '" + gone.yaml_path + "' (missing or not a regular file)");
}

TEST(Opv2vYaml, AcceptsOpv2vSpellingsAndUnits) {
  Fixture f;
  // OPV2V writes true_ego_pos, PyYAML writes exponents and explicit signs; speeds in m/s
  // on request; "vehicles:" with nothing is an empty frame.
  f.put("641/000068.yaml",
        "lidar_pose: [+1.0e+1, 2, 3, 0, 0, 0]\ntrue_ego_pos: [1, 2, 3, 0, 45, 0]\n"
        "vehicles:\n");
  Opv2vLoadOptions options;
  options.convention = AxisConvention::kCarla;
  options.load_point_cloud = false;
  const auto r = load(f, 641, 0, options);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value->lidar_pose.x_m, 10.0);
  ASSERT_TRUE(r.value->true_ego_pose.has_value());
  EXPECT_NEAR(r.value->true_ego_pose->yaw_rad, 45 * kDeg, kTol);
  EXPECT_TRUE(r.value->objects.empty());

  options.speed_unit = SpeedUnit::kMetresPerSecond;
  const auto mps = load(f, 650, 0, options);
  ASSERT_TRUE(mps.ok()) << mps.error;
  EXPECT_EQ(mps.value->objects[1].speed_mps, 36.0);
}

TEST(Opv2vScenarioLoading, SkipsTheBadFrameAndReportsIt) {
  Fixture f;
  f.put("641/000070.yaml", frame_yaml("[1, 2, 3, 0, .nan, 0]"));
  Opv2vLoadOptions options;
  options.load_point_cloud = false;
  const auto s = f.scenario();
  const auto out = load_opv2v_scenario_frames(s, options);
  EXPECT_EQ(out.report.loaded_frames, 4u);
  EXPECT_EQ(out.report.skipped_frames, 1u);
  ASSERT_EQ(out.report.problems.size(), 1u);
  EXPECT_EQ(out.report.problems[0], std::string(kScenario) +
                                        "/641/000070.yaml: lidar_pose[4] (yaw): \".nan\" is not "
                                        "a finite number");
  // Time-major order: all agents of 000068 (by id), then 641's 000072.
  ASSERT_EQ(out.frames.size(), 4u);
  EXPECT_EQ(out.frames[0].agent_id, -1);
  EXPECT_EQ(out.frames[1].agent_id, 641);
  EXPECT_EQ(out.frames[2].agent_id, 650);
  EXPECT_EQ(out.frames[3].stem, "000072");

  // The visitor hands over one frame at a time and counts the same way (the RSU frame has
  // no cloud, so with clouds it is skipped too).
  std::size_t seen = 0;
  const auto report = visit_opv2v_scenario_frames(s, Opv2vLoadOptions{}, [&seen](Opv2vFrame&& fr) {
    EXPECT_FALSE(fr.point_cloud.points.empty());
    ++seen;
  });
  EXPECT_EQ(seen, 3u);
  EXPECT_EQ(report.loaded_frames, 3u);
  EXPECT_EQ(report.skipped_frames, 2u);
}

}  // namespace
}  // namespace cooperrisk::io
