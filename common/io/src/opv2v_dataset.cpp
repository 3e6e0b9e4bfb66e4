// Dataset index, frame loading and the convention conversion of a loaded frame.
#include <algorithm>
#include <charconv>
#include <filesystem>
#include <set>
#include <system_error>
#include <tuple>

#include "opv2v_detail.hpp"
#include "text_file.hpp"

namespace cooperrisk::io {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kStemDigits = 6;

// The entries of directory `dir` (sorted by name); false with `error` set on failure.
bool list_directory(const fs::path& dir, std::vector<fs::directory_entry>& out,
                    std::string& error) {
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  for (; !ec && it != fs::directory_iterator(); it.increment(ec)) out.push_back(*it);
  if (ec) {
    error = "cannot list '" + dir.string() + "': " + ec.message();
    return false;
  }
  std::sort(out.begin(), out.end(),
            [](const auto& a, const auto& b) { return a.path().filename() < b.path().filename(); });
  return true;
}

std::optional<int> agent_id_from_name(const std::string& name) {
  int id = 0;
  const char* end = name.data() + name.size();
  const auto [ptr, ec] = std::from_chars(name.data(), end, id);
  if (name.empty() || ec != std::errc{} || ptr != end) return std::nullopt;
  return id;
}

bool is_frame_stem(const std::string& stem) {
  return stem.size() == kStemDigits &&
         std::all_of(stem.begin(), stem.end(), [](char c) { return c >= '0' && c <= '9'; });
}

bool index_agent(const fs::path& dir, int id, Opv2vAgent& agent, std::string& error) {
  std::vector<fs::directory_entry> entries;
  if (!list_directory(dir, entries, error)) return false;
  agent.id = id;
  agent.is_infrastructure = id < 0;
  agent.path = dir.string();
  std::set<std::string> names;
  for (const auto& e : entries) names.insert(e.path().filename().string());
  for (const auto& e : entries) {
    const fs::path file = e.path().filename();
    const std::string stem = file.stem().string();
    if (file.extension() != ".yaml" || !is_frame_stem(stem)) continue;
    Opv2vFrameFiles frame{stem, e.path().string(), {}};
    if (names.contains(stem + ".pcd")) {
      frame.lidar_path = (dir / (stem + ".pcd")).string();
    } else if (names.contains(stem + ".bin")) {
      frame.lidar_path = (dir / (stem + ".bin")).string();
    }
    agent.frames.push_back(std::move(frame));
  }
  return true;
}

std::string frame_source(const Opv2vScenario& scenario, const Opv2vAgent& agent,
                         const std::string& file) {
  return scenario.name + "/" + fs::path(agent.path).filename().string() + "/" + file;
}

void to_right_handed(Opv2vFrame& frame) {
  frame.lidar_pose = mirror_y(frame.lidar_pose);
  if (frame.true_ego_pose) frame.true_ego_pose = mirror_y(*frame.true_ego_pose);
  for (auto& o : frame.objects) {
    // The object's full orientation mirrors like a pose: roll kept, pitch and yaw negated.
    o.box = mirror_y(o.box);
    o.pitch_rad = -o.pitch_rad;
  }
  for (auto& p : frame.point_cloud.points) p.y = -p.y;
  frame.convention = AxisConvention::kRightHanded;
}

}  // namespace

ReadResult<Opv2vDataset> index_opv2v_dataset(const std::string& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    return {std::nullopt, "dataset root '" + root + "': missing or not a directory"};
  }
  std::vector<fs::directory_entry> entries;
  std::string error;
  if (!list_directory(root, entries, error)) return {std::nullopt, "dataset root: " + error};
  Opv2vDataset dataset;
  dataset.root = root;
  for (const auto& e : entries) {
    if (!e.is_directory(ec)) continue;
    std::vector<fs::directory_entry> children;
    if (!list_directory(e.path(), children, error)) return {std::nullopt, "dataset: " + error};
    Opv2vScenario scenario{e.path().filename().string(), e.path().string(), {}};
    for (const auto& c : children) {
      const auto id = agent_id_from_name(c.path().filename().string());
      if (!id || !c.is_directory(ec)) continue;
      if (!index_agent(c.path(), *id, scenario.agents.emplace_back(), error)) {
        return {std::nullopt, "dataset: " + error};
      }
    }
    if (scenario.agents.empty()) continue;  // not a scenario folder
    std::sort(scenario.agents.begin(), scenario.agents.end(),
              [](const Opv2vAgent& a, const Opv2vAgent& b) { return a.id < b.id; });
    dataset.scenarios.push_back(std::move(scenario));
  }
  if (dataset.scenarios.empty()) {
    return {std::nullopt, "dataset root '" + root +
                              "': no scenario folders (expected <root>/<scenario>/<agent_id>/, "
                              "agent ids are integers)"};
  }
  return {std::move(dataset), {}};
}

ReadResult<Opv2vFrame> load_opv2v_frame(const Opv2vScenario& scenario, const Opv2vAgent& agent,
                                        const Opv2vFrameFiles& files,
                                        const Opv2vLoadOptions& options) {
  const std::string yaml_source = frame_source(scenario, agent, files.stem + ".yaml");
  auto text = detail::read_text_file(files.yaml_path, yaml_source);
  if (!text.ok()) return {std::nullopt, std::move(text.error)};
  Opv2vFrame frame;
  frame.scenario = scenario.name;
  frame.agent_id = agent.id;
  frame.is_infrastructure = agent.is_infrastructure;
  frame.stem = files.stem;
  frame.convention = AxisConvention::kCarla;
  if (auto error = detail::parse_opv2v_yaml(*text.value, yaml_source, options.speed_unit, frame);
      !error.empty()) {
    return {std::nullopt, std::move(error)};
  }
  if (options.load_point_cloud) {
    if (files.lidar_path.empty()) {
      return {std::nullopt, yaml_source + ": no point cloud beside it (expected " + files.stem +
                                ".pcd or " + files.stem + ".bin)"};
    }
    auto cloud = read_opv2v_point_cloud(
        files.lidar_path,
        frame_source(scenario, agent, fs::path(files.lidar_path).filename().string()));
    if (!cloud.ok()) return {std::nullopt, std::move(cloud.error)};
    frame.point_cloud = std::move(*cloud.value);
  }
  if (options.convention == AxisConvention::kRightHanded) to_right_handed(frame);
  return {std::move(frame), {}};
}

Opv2vLoadReport visit_opv2v_scenario_frames(const Opv2vScenario& scenario,
                                            const Opv2vLoadOptions& options,
                                            const std::function<void(Opv2vFrame&&)>& sink) {
  // (stem, agent id, agent index, frame index): the time-major order of the pass.
  std::vector<std::tuple<std::string, int, std::size_t, std::size_t>> order;
  for (std::size_t a = 0; a < scenario.agents.size(); ++a) {
    const auto& agent = scenario.agents[a];
    for (std::size_t f = 0; f < agent.frames.size(); ++f) {
      order.emplace_back(agent.frames[f].stem, agent.id, a, f);
    }
  }
  std::sort(order.begin(), order.end());
  Opv2vLoadReport report;
  for (const auto& [stem, id, a, f] : order) {
    const auto& agent = scenario.agents[a];
    auto frame = load_opv2v_frame(scenario, agent, agent.frames[f], options);
    if (!frame.ok()) {
      ++report.skipped_frames;
      if (report.problems.size() < options.max_problems) {
        report.problems.push_back(std::move(frame.error));
      }
      continue;
    }
    ++report.loaded_frames;
    if (sink) sink(std::move(*frame.value));
  }
  return report;
}

Opv2vScenarioFrames load_opv2v_scenario_frames(const Opv2vScenario& scenario,
                                               const Opv2vLoadOptions& options) {
  Opv2vScenarioFrames out;
  out.report = visit_opv2v_scenario_frames(
      scenario, options, [&out](Opv2vFrame&& f) { out.frames.push_back(std::move(f)); });
  return out;
}

std::vector<Opv2vObject> objects_in_lidar_frame(const Opv2vFrame& frame) {
  const Transform3 world_to_lidar = inverse(pose_to_world(frame.lidar_pose, frame.convention));
  std::vector<Opv2vObject> out = frame.objects;
  for (auto& o : out) {
    const msg::Pose3 world{o.box.x_m, o.box.y_m, o.box.z_m, o.roll_rad, o.pitch_rad, o.box.yaw_rad};
    const msg::Pose3 local =
        matrix_to_pose(world_to_lidar * pose_to_world(world, frame.convention), frame.convention);
    o.box.x_m = local.x_m;
    o.box.y_m = local.y_m;
    o.box.z_m = local.z_m;
    o.box.yaw_rad = local.yaw_rad;
    o.roll_rad = local.roll_rad;
    o.pitch_rad = local.pitch_rad;
  }
  return out;
}

}  // namespace cooperrisk::io
