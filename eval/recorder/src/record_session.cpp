#include "cooperrisk/eval/record_session.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cooperrisk/bus/qos.hpp"

namespace cooperrisk::eval {

using Steady = std::chrono::steady_clock;

std::optional<std::string> validate(const RecordConfig& c) {
  if (c.output.empty()) return "output: required (the recording to write, .db)";
  if (!(c.duration_s >= 0.0)) return "duration_s: expected >= 0 (0 = no limit)";
  if (!(c.idle_s >= 0.0)) return "idle_s: expected >= 0";
  if (!(c.commit_interval_ms > 0.0)) return "commit_interval_ms: expected > 0";
  if (c.node_name.empty()) return "node_name: must not be empty";
  // The writer's own keys (recording_writer.cpp) and the ones of process_metadata().
  static const std::set<std::string, std::less<>> kReserved = {
      "schema_version", "tool_version",       "bus_kind",    "scenario",
      "command_line",   "start_wall_time_ns", "start_wall_time_utc", "end_wall_time_ns",
      "message_count",  "closed_cleanly",     "dds_domain"};
  for (const std::string& entry : c.metadata) {
    const auto eq = entry.find('=');
    const std::string key = entry.substr(0, eq);
    const bool key_ok = !key.empty() && std::all_of(key.begin(), key.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '_' || ch == '.';
    });
    if (eq == std::string::npos || !key_ok)
      return "metadata: '" + entry + "': expected KEY=VALUE with a key of [A-Za-z0-9_.]";
    if (kReserved.count(key) != 0)
      return "metadata: '" + key + "' is the recorder's own key" +
             (key == "scenario" ? " (set scenario: instead)" : "");
  }
  return std::nullopt;
}

Result<std::vector<RecordedTopic>> recorded_topics(const RecordConfig& config) {
  auto topics = default_recorded_topics();
  for (const auto& spec : config.topics) {
    const auto eq = spec.find('=');
    msg::MessageType type{};
    if (eq == std::string::npos || !parse_message_type(spec.substr(eq + 1), type))
      return RecordingError{"topic '" + spec + "': expected TOPIC=Type, e.g. v2x/risk_map_b=RiskMap"};
    const std::string name = spec.substr(0, eq);
    if (!bus::is_portable_topic_name(name))
      return RecordingError{"topic '" + spec +
                            "': topic name is not portable ([A-Za-z_/][A-Za-z0-9_/]*)"};
    const RecordedTopic t{name, type};
    if (std::find(topics.begin(), topics.end(), t) == topics.end()) topics.push_back(t);
  }
  return topics;
}

RunMetadata process_metadata(const std::string& tool_version, const std::string& bus_kind,
                             const RecordConfig& config, std::uint32_t dds_domain) {
  RunMetadata meta;
  meta.tool_version = tool_version;
  meta.bus_kind = bus_kind;
  meta.scenario = config.scenario;
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!all.empty() && all.back() == '\0') all.pop_back();
  for (auto& c : all) {
    if (c == '\0') c = ' ';
  }
  meta.command_line = all;
  meta.extra["dds_domain"] = std::to_string(dds_domain);
  for (const std::string& entry : config.metadata) {  // validate(): every entry has '='
    const auto eq = entry.find('=');
    meta.extra[entry.substr(0, eq)] = entry.substr(eq + 1);
  }
  return meta;
}

Result<std::unique_ptr<RecordingWriter>> create_recording(const RecordConfig& config,
                                                          const RunMetadata& metadata,
                                                          const Clock& wall_clock) {
  RecordingWriterOptions options;
  options.overwrite = config.overwrite;
  options.commit_interval_ns = static_cast<std::int64_t>(config.commit_interval_ms * 1e6);
  return RecordingWriter::create(config.output, metadata, wall_clock, options);
}

std::string summary_json(const RecordSummary& s, const std::string& output) {
  nlohmann::json per_topic = nlohmann::json::object();
  for (const auto& c : s.counts) per_topic[c.topic.topic] = c.messages;
  return nlohmann::json{{"output", output},        {"messages", s.messages},
                        {"ticks", s.ticks},        {"failed", s.failed},
                        {"seconds", s.seconds},    {"stopped_by", s.stopped_by},
                        {"closed", s.closed},      {"topics", per_topic}}
      .dump();
}

std::string summary_table(const RecordSummary& s, const std::string& output) {
  std::ostringstream out;
  out << "recorded " << s.messages << " messages (" << s.ticks << " ticks) in " << std::fixed
      << std::setprecision(1) << s.seconds << " s to " << output << ", stopped by "
      << s.stopped_by << "\n";
  for (const auto& c : s.counts) {
    out << "  " << std::left << std::setw(24) << c.topic.topic << std::right << std::setw(10)
        << c.messages;
    if (c.failed > 0) out << "  (" << c.failed << " failed)";
    out << "\n";
  }
  return out.str();
}

struct RecordSession::State {
  bus::Bus& bus;
  RecordConfig config;
  std::unique_ptr<RecordingWriter> writer;
  Recorder recorder;
  bus::Publisher<msg::Status> report;
  bus::Subscription<msg::Clock> report_clock;

  State(bus::Bus& b, std::unique_ptr<RecordingWriter> w, std::vector<RecordedTopic> topics,
        const RecordConfig& c)
      : bus(b),
        config(c),
        writer(std::move(w)),
        recorder(b, *writer, std::move(topics), RecorderOptions{c.ticks, recorder_qos(c.transient_local)}) {}

  void snapshot(RecordSummary& s, Steady::time_point start) const {
    s.messages = recorder.messages();
    s.ticks = recorder.ticks();
    s.counts = recorder.counts();
    s.failed = 0;
    for (const auto& c : s.counts) s.failed += c.failed;
    s.seconds = std::chrono::duration<double>(Steady::now() - start).count();
  }
};

RecordSession::RecordSession(bus::Bus& bus, std::unique_ptr<RecordingWriter> writer,
                             std::vector<RecordedTopic> topics, const RecordConfig& config)
    : state_(std::make_unique<State>(bus, std::move(writer), std::move(topics), config)) {
  if (config.report_as.empty()) return;
  State& s = *state_;
  s.report = bus.advertise<msg::Status>("v2x/status", bus::QoS::reliable());
  s.report_clock = bus.subscribe<msg::Clock>(
      "v2x/clock", bus::QoS::reliable(100), [&s](const msg::Clock& c, const bus::SampleInfo&) {
        if (s.recorder.finished()) return;
        msg::Status status;
        status.node_name = s.config.report_as;
        status.stamp_ns = c.sim_time_ns;
        status.health = msg::Health::kOk;
        status.counters.push_back({"tick", c.tick});
        s.report.publish(status);
      });
}

RecordSession::~RecordSession() = default;

RecordSummary RecordSession::run(const std::function<bool()>& keep_running,
                                 const std::function<void(const RecordSummary&)>& progress,
                                 std::chrono::nanoseconds progress_interval) {
  using namespace std::chrono_literals;
  State& s = *state_;
  const RecordConfig& c = s.config;
  RecordSummary summary;
  summary.stopped_by = "signal";
  const auto start = Steady::now();
  auto last_progress = start;
  auto last_activity = start;
  std::uint64_t last_count = 0;
  while (!keep_running || keep_running()) {
    s.bus.spin_once(20ms);
    if (!s.writer->poll()) {
      summary.stopped_by = "write error";
      break;
    }
    const auto now = Steady::now();
    if (s.recorder.messages() != last_count) {
      last_count = s.recorder.messages();
      last_activity = now;
    }
    if (c.duration_s > 0 && std::chrono::duration<double>(now - start).count() >= c.duration_s) {
      summary.stopped_by = "duration";
      break;
    }
    if (c.ticks > 0 &&
        (s.recorder.finished() ||
         (s.recorder.ticks() >= c.ticks &&
          std::chrono::duration<double>(now - last_activity).count() >= c.idle_s))) {
      summary.stopped_by = "ticks";
      break;
    }
    if (progress && now - last_progress >= progress_interval) {
      last_progress = now;
      s.snapshot(summary, start);
      progress(summary);
    }
  }
  // What has arrived is recorded too: a stop request after a replayer's acknowledgments
  // (every sample is in the readers' caches) must lose nothing.
  // (Bounded, for a stream that never pauses.)
  if (summary.stopped_by != "write error") {
    const auto drain_end = Steady::now() + 2s;
    while (s.bus.spin_once(std::chrono::nanoseconds(0)) > 0 && Steady::now() < drain_end) {
    }
  }
  if (s.report) (void)s.report.wait_for_acknowledgments(2s);  // the last report reaches the world
  summary.closed = s.writer->close();
  s.snapshot(summary, start);
  if (!s.recorder.error().empty()) summary.error = s.recorder.error();
  if ((!summary.closed || summary.stopped_by == "write error") && !s.writer->error().empty())
    summary.error += (summary.error.empty() ? "" : "; ") + s.writer->error();
  return summary;
}

}  // namespace cooperrisk::eval
