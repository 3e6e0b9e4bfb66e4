#include "cooperrisk/eval/world_recording.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace cooperrisk::eval {
namespace {

constexpr double kMaxRateHz = 1000.0;

std::int64_t to_ns(double seconds) { return std::llround(seconds * 1e9); }

// Objects by id while recording; moved into the sorted vector at the end.
using ObjectMap = std::map<std::uint32_t, ObjectTrack>;

void record_objects(const sim::WorldSource& world, std::int64_t stamp_ns, ObjectMap& objects) {
  for (const msg::GroundTruthObject& o : world.objects()) {
    auto [it, inserted] = objects.try_emplace(o.object_id);
    ObjectTrack& track = it->second;
    if (inserted) {
      track.object_id = o.object_id;
      track.object_class = o.object_class;
      track.length_m = o.box.length_m;
      track.width_m = o.box.width_m;
      track.height_m = o.box.height_m;
    }
    track.states.push_back({stamp_ns, o.box.x_m, o.box.y_m, o.box.yaw_rad, o.vx_mps, o.vy_mps});
  }
}

void record_cavs(const sim::WorldSource& world, std::int64_t stamp_ns,
                 std::vector<CavTrack>& cavs) {
  for (const sim::AgentState& a : world.agents()) {
    if (a.kind != sim::AgentKind::kCav) continue;
    auto it = std::find_if(cavs.begin(), cavs.end(),
                           [&](const CavTrack& c) { return c.agent_id == a.agent_id; });
    if (it == cavs.end()) {
      cavs.push_back({a.agent_id, a.object_id, {}});
      it = std::prev(cavs.end());
    }
    it->poses.push_back({stamp_ns, a.pose.x_m, a.pose.y_m, a.pose.yaw_rad, 0.0, 0.0});
  }
}

}  // namespace

RecordingResult record_world(sim::WorldSource& world, double duration_s, double rate_hz,
                             const ProgressCallback& progress) {
  RecordingResult result;
  if (!(rate_hz > 0.0 && rate_hz <= kMaxRateHz)) {
    result.error = "world_rate_hz = " + std::to_string(rate_hz) + ", expected in (0, 1000]";
    return result;
  }
  if (!(duration_s > 0.0)) {
    result.error = "duration_s = " + std::to_string(duration_s) + ", expected > 0";
    return result;
  }
  const double t0 = world.time_s();
  double end = t0 + duration_s;
  if (const auto data_end = world.end_time_s()) end = std::min(end, *data_end);
  if (!std::isfinite(end)) {
    result.error = "duration_s: a generated world runs forever; give a duration";
    return result;
  }
  // The small epsilon keeps a tick at an end that is a multiple of the period.
  const auto ticks = static_cast<std::size_t>(std::floor((end - t0) * rate_hz + 1e-6)) + 1;
  ObjectMap objects;
  WorldRecording& rec = result.recording;
  rec.tick_stamps_ns.reserve(ticks);
  for (std::size_t k = 0; k < ticks; ++k) {
    const double t = t0 + static_cast<double>(k) / rate_hz;
    world.advance_to(t);
    const std::int64_t stamp = to_ns(t);
    rec.tick_stamps_ns.push_back(stamp);
    record_objects(world, stamp, objects);
    record_cavs(world, stamp, rec.cavs);
    if (progress) progress(static_cast<double>(k + 1) / static_cast<double>(ticks));
  }
  rec.objects.reserve(objects.size());
  for (auto& [id, track] : objects) rec.objects.push_back(std::move(track));
  return result;
}

}  // namespace cooperrisk::eval
