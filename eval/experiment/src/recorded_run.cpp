#include "cooperrisk/eval/recorded_run.hpp"

#include <algorithm>
#include <set>
#include <sstream>

#include "cooperrisk/eval/recording_reader.hpp"

namespace cooperrisk::eval {
namespace {

constexpr const char* kPlanSuffix = "/plan";

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

std::string value_or(const std::map<std::string, std::string>& m, const std::string& key,
                     const std::string& fallback) {
  const auto it = m.find(key);
  return it == m.end() || it->second.empty() ? fallback : it->second;
}

}  // namespace

RecordedRun rebuild_run(std::vector<RecordedMessage> messages,
                        const std::map<std::string, std::string>& metadata,
                        const PlanCollisionConfig& collision) {
  std::stable_sort(messages.begin(), messages.end(), [](const auto& a, const auto& b) {
    return a.receive_time_ns < b.receive_time_ns;
  });
  RecordedRun out;
  out.metadata = metadata;
  out.messages = messages.size();
  PlanningResult& r = out.result;

  // Plan variants: names in topic order, the first on v2x/plan.
  const std::vector<std::string> named = split_list(value_or(metadata, "plan_variants", ""));
  const auto variant_of_topic = [&](const std::string& topic) -> std::string {
    if (topic == "v2x/plan") return named.empty() ? std::string("primary") : named.front();
    return topic.substr(0, topic.size() - std::char_traits<char>::length(kPlanSuffix));
  };
  std::vector<std::string> variants = named;

  std::map<std::int64_t, msg::GroundTruth> truth;  // by stamp
  std::map<std::int64_t, std::map<std::string, msg::DetectionFrame>> detections;
  std::map<std::int64_t, std::map<std::string, msg::FusedObjects>> objects;
  std::map<std::string, std::vector<msg::PredictionSet>> predictions;
  std::map<std::string, std::map<std::string, std::vector<msg::Plan>>> plans;  // variant, ego
  std::int64_t latest_truth_stamp = 0;
  for (RecordedMessage& m : messages) {
    const std::string& topic = m.topic;
    if (auto* g = std::get_if<msg::GroundTruth>(&m.message); g && topic == "v2x/ground_truth") {
      latest_truth_stamp = g->stamp_ns;
      if (!truth.emplace(g->stamp_ns, std::move(*g)).second) ++out.duplicate_truth_frames;
    } else if (auto* d = std::get_if<msg::DetectionFrame>(&m.message)) {
      if (topic == "v2x/fused_detections") {
        detections[d->publish_stamp_ns][d->agent_id] = std::move(*d);
      } else if (topic == "v2x/ego_detections") {
        r.pipeline.own_frames[latest_truth_stamp].push_back(std::move(*d));
      } else if (topic == "v2x/detections") {
        r.pipeline.shared_frames[latest_truth_stamp].push_back(std::move(*d));
      }
    } else if (auto* o = std::get_if<msg::FusedObjects>(&m.message);
               o && topic == "v2x/fused_objects") {
      objects[o->stamp_ns][o->ego_id] = std::move(*o);
    } else if (auto* p = std::get_if<msg::PredictionSet>(&m.message);
               p && topic == "v2x/predictions") {
      predictions[p->ego_id].push_back(std::move(*p));
    } else if (auto* plan = std::get_if<msg::Plan>(&m.message)) {
      if (topic != "v2x/plan" && (topic.size() <= std::char_traits<char>::length(kPlanSuffix) ||
                                  !topic.ends_with(kPlanSuffix)))
        continue;
      const std::string variant = variant_of_topic(topic);
      if (std::find(variants.begin(), variants.end(), variant) == variants.end())
        variants.push_back(variant);
      plans[variant][plan->ego_id].push_back(std::move(*plan));
    } else if (auto* st = std::get_if<msg::Status>(&m.message); st && topic == "v2x/status") {
      for (const msg::StageLatency& l : st->latencies) {
        r.stage_latencies[l.stage].add(l.latency_s);
      }
    }
  }
  for (auto& [stamp, frame] : truth) r.truth.push_back(std::move(frame));
  std::vector<ViewRecord>& ticks = r.pipeline.ticks["fusion"];
  std::set<std::string> egos;
  for (const msg::GroundTruth& g : r.truth) {
    ViewRecord v;
    v.truth = g;
    if (auto it = detections.find(g.stamp_ns); it != detections.end()) {
      v.detections = std::move(it->second);
      detections.erase(it);
    }
    if (auto it = objects.find(g.stamp_ns); it != objects.end()) {
      v.objects = std::move(it->second);
      objects.erase(it);
    }
    for (const auto& [ego, view] : v.objects) egos.insert(ego);
    ticks.push_back(std::move(v));
  }
  for (const auto& [stamp, views] : detections) out.unmatched_views += views.size();
  for (const auto& [stamp, views] : objects) out.unmatched_views += views.size();
  for (auto& [ego, sets] : predictions) {
    std::stable_sort(sets.begin(), sets.end(),
                     [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; });
  }
  r.predictions_by_ego = std::move(predictions);
  for (auto& [variant, by_ego] : plans) {
    for (auto& [ego, list] : by_ego) {
      std::stable_sort(list.begin(), list.end(),
                       [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; });
    }
    r.variants[variant] = score_plans(std::move(by_ego), r.truth, collision);
  }
  r.driven = driven_metrics(r.truth, std::vector<std::string>(egos.begin(), egos.end()));

  out.labels.scenario = value_or(metadata, "scenario", "");
  out.labels.perception = value_or(metadata, "perception", "");
  out.labels.predictor = value_or(metadata, "predictor", "");
  out.labels.variants = variants;
  out.closed_loop = value_or(metadata, "closed_loop", "false") == "true";
  return out;
}

Result<RecordedRun> load_recorded_run(const std::string& path,
                                      const PlanCollisionConfig& collision) {
  auto reader = RecordingReader::open(path);
  if (!reader) return RecordingError{reader.error()};
  auto messages = (*reader)->read_all();
  if (!messages) return RecordingError{messages.error()};
  RecordedRun run = rebuild_run(std::move(*messages), (*reader)->metadata(), collision);
  if (run.result.truth.empty())
    return RecordingError{path + ": no ground truth (v2x/ground_truth) in the recording"};
  return run;
}

std::map<std::string, std::string> run_metadata_of(const RunLabels& labels, bool closed_loop,
                                                   const nlohmann::json& run_config) {
  std::string variants;
  for (const std::string& v : labels.variants) variants += (variants.empty() ? "" : ",") + v;
  return {{"scenario", labels.scenario},
          {"perception", labels.perception},
          {"predictor", labels.predictor},
          {"plan_variants", variants},
          {"closed_loop", closed_loop ? "true" : "false"},
          {"run_config", run_config.dump()}};
}

}  // namespace cooperrisk::eval
