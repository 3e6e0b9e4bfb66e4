// The per-frame YAML of OPV2V-layout datasets, parsed with yaml-cpp. yaml-cpp throws on
// syntax errors and on some misuse, so the whole parse runs inside one try block; the
// field checks themselves never rely on exceptions (node types are checked first).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>

#include "opv2v_detail.hpp"

namespace cooperrisk::io::detail {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kKmhToMps = 1.0 / 3.6;

constexpr std::array<const char*, 6> kPoseNames = {"x", "y", "z", "roll", "yaw", "pitch"};
constexpr std::array<const char*, 3> kXyzNames = {"x", "y", "z"};
constexpr std::array<const char*, 3> kAngleNames = {"roll", "yaw", "pitch"};

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      return "\"" + n.Scalar() + "\"";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

msg::ObjectClass class_from_obj_type(const std::string& obj_type) {
  const std::string t = lower(obj_type);
  if (t.empty() || t == "car" || t == "vehicle" || t == "van") return msg::ObjectClass::kCar;
  if (t == "truck") return msg::ObjectClass::kTruck;
  if (t == "bus") return msg::ObjectClass::kBus;
  if (t == "pedestrian") return msg::ObjectClass::kPedestrian;
  if (t == "cyclist" || t == "bicycle") return msg::ObjectClass::kCyclist;
  if (t == "motorcycle" || t == "motorcyclist" || t == "scooter") {
    return msg::ObjectClass::kMotorcycle;
  }
  return msg::ObjectClass::kUnknown;
}

class FrameParser {
 public:
  FrameParser(const std::string& source, SpeedUnit unit) : source_(source), unit_(unit) {}

  [[nodiscard]] const std::string& error() const { return error_; }

  bool parse(const YAML::Node& root, Opv2vFrame& frame) {
    if (!root.IsMap()) return fail("", "expected a map at the top level, got " + describe(root));
    std::array<double, 6> v{};
    if (!read_list(root, "lidar_pose", "", kPoseNames, v.data())) return false;
    frame.lidar_pose = to_pose(v);
    // V2XPnP writes true_ego_pose, OPV2V (OpenCDA) true_ego_pos; same layout.
    for (const char* key : {"true_ego_pose", "true_ego_pos"}) {
      if (!root[key].IsDefined()) continue;
      if (!read_list(root, key, "", kPoseNames, v.data())) return false;
      frame.true_ego_pose = to_pose(v);
      break;
    }
    const YAML::Node vehicles = root["vehicles"];
    if (!vehicles.IsDefined()) return fail("", "missing field vehicles");
    if (vehicles.IsNull()) return true;  // "vehicles:" with nothing: no objects
    if (!vehicles.IsMap()) {
      return fail("vehicles", "expected a map {id: {...}}, got " + describe(vehicles));
    }
    for (auto it = vehicles.begin(); it != vehicles.end(); ++it) {
      if (!read_vehicle(it->first, it->second, frame.objects.emplace_back())) return false;
    }
    std::sort(frame.objects.begin(), frame.objects.end(),
              [](const Opv2vObject& a, const Opv2vObject& b) { return a.id < b.id; });
    return true;
  }

 private:
  bool fail(const std::string& field, const std::string& what) {
    error_ = source_ + ": " + (field.empty() ? "" : field + ": ") + what;
    return false;
  }

  static msg::Pose3 to_pose(const std::array<double, 6>& v) {
    // File order [x, y, z, roll, yaw, pitch], degrees.
    return {v[0], v[1], v[2], v[3] * kDegToRad, v[5] * kDegToRad, v[4] * kDegToRad};
  }

  // A YAML float scalar read with from_chars (yaml-cpp's own conversion goes through a
  // stringstream with base detection). The YAML spellings of NaN and infinity are
  // recognised only to name them in the message.
  bool read_number(const YAML::Node& n, const std::string& field, double& out) {
    if (!n.IsScalar()) return fail(field, "expected a number, got " + describe(n));
    std::string_view text = n.Scalar();
    const std::string lowered = lower(std::string(text));
    if (lowered == ".nan" || lowered == ".inf" || lowered == "-.inf" || lowered == "+.inf") {
      return fail(field, describe(n) + " is not a finite number");
    }
    if (text.size() > 1 && text[0] == '+') text.remove_prefix(1);
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, out);
    if (text.empty() || ec != std::errc{} || ptr != end) {
      return fail(field, describe(n) + " is not a number");
    }
    if (!std::isfinite(out)) return fail(field, describe(n) + " is not a finite number");
    return true;
  }

  // parent[key] as a list of names.size() numbers; `prefix` is the parent's field path.
  template <std::size_t N>
  bool read_list(const YAML::Node& parent, const char* key, const std::string& prefix,
                 const std::array<const char*, N>& names, double* out) {
    const std::string field = prefix.empty() ? key : prefix + "/" + key;
    const YAML::Node list = parent[key];
    if (!list.IsDefined()) return fail(prefix, std::string("missing field ") + key);
    std::string expected = "expected a list of " + std::to_string(N) + " numbers [";
    for (std::size_t i = 0; i < N; ++i) expected += (i ? ", " : "") + std::string(names[i]);
    expected += "], got ";
    if (!list.IsSequence()) return fail(field, expected + describe(list));
    if (list.size() != N) return fail(field, expected + std::to_string(list.size()) + " values");
    for (std::size_t i = 0; i < N; ++i) {
      const std::string element = field + "[" + std::to_string(i) + "] (" + names[i] + ")";
      if (!read_number(list[i], element, out[i])) return false;
    }
    return true;
  }

  bool read_vehicle(const YAML::Node& key, const YAML::Node& value, Opv2vObject& obj) {
    const std::string text = key.IsScalar() ? key.Scalar() : std::string();
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, obj.id);
    if (text.empty() || ec != std::errc{} || ptr != end) {
      return fail("vehicles", "key " + describe(key) + " is not an integer vehicle id");
    }
    const std::string where = "vehicles/" + text;
    if (!value.IsMap()) return fail(where, "expected a map, got " + describe(value));
    std::array<double, 3> location{};
    std::array<double, 3> center{};
    std::array<double, 3> extent{};
    std::array<double, 3> angle{};
    if (!read_list(value, "location", where, kXyzNames, location.data()) ||
        !read_list(value, "center", where, kXyzNames, center.data()) ||
        !read_list(value, "extent", where, kXyzNames, extent.data()) ||
        !read_list(value, "angle", where, kAngleNames, angle.data())) {
      return false;
    }
    for (std::size_t i = 0; i < 3; ++i) {
      if (extent[i] < 0.0) {
        return fail(where + "/extent[" + std::to_string(i) + "] (" + kXyzNames[i] + ")",
                    describe(value["extent"][i]) + " is negative, expected a half size >= 0");
      }
    }
    const YAML::Node speed = value["speed"];
    if (!speed.IsDefined()) return fail(where, "missing field speed");
    if (!read_number(speed, where + "/speed", obj.speed_mps)) return false;
    if (obj.speed_mps < 0.0) {
      return fail(where + "/speed", describe(speed) + " is negative, expected a speed >= 0");
    }
    if (unit_ == SpeedUnit::kKilometresPerHour) obj.speed_mps *= kKmhToMps;
    if (const YAML::Node type = value["obj_type"]; type.IsDefined()) {
      if (!type.IsScalar())
        return fail(where + "/obj_type", "expected a string, got " + describe(type));
      obj.obj_type = type.Scalar();
    }
    obj.object_class = class_from_obj_type(obj.obj_type);
    obj.box.x_m = location[0] + center[0];
    obj.box.y_m = location[1] + center[1];
    obj.box.z_m = location[2] + center[2];
    obj.box.length_m = 2.0 * extent[0];
    obj.box.width_m = 2.0 * extent[1];
    obj.box.height_m = 2.0 * extent[2];
    obj.roll_rad = angle[0] * kDegToRad;
    obj.box.yaw_rad = angle[1] * kDegToRad;
    obj.pitch_rad = angle[2] * kDegToRad;
    return true;
  }

  const std::string& source_;
  SpeedUnit unit_;
  std::string error_;
};

}  // namespace

std::string parse_opv2v_yaml(std::string_view text, const std::string& source, SpeedUnit speed_unit,
                             Opv2vFrame& frame) {
  try {
    const YAML::Node root = YAML::Load(std::string(text));
    FrameParser parser(source, speed_unit);
    if (!parser.parse(root, frame)) return parser.error();
    return {};
  } catch (const YAML::Exception& e) {
    // e.mark.line is 0-based; e.msg is the reason without the position.
    if (e.mark.is_null()) return source + ": YAML error: " + e.msg;
    return source + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
  } catch (const std::exception& e) {
    return source + ": cannot parse YAML: " + e.what();
  }
}

}  // namespace cooperrisk::io::detail
