#pragma once
// One recording run on a bus: what `cooperrisk record` and the cooperrisk-recorder
// process share. RecordConfig holds the settings (the record command's flags, the
// recorder process's config file); RecordSession subscribes to the topics, writes
// every message, stops on a duration, a tick count, a write error or the caller's
// stop request, and closes the recording (closed_cleanly = 1).
//
// Threading: run() spins the bus on the calling thread, which must be the only thread
// using the bus's spin-delivered callbacks and the writer.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cooperrisk/bus/bus.hpp"
#include "cooperrisk/core/clock.hpp"
#include "cooperrisk/eval/recorder.hpp"
#include "cooperrisk/eval/recording.hpp"
#include "cooperrisk/eval/recording_writer.hpp"

namespace cooperrisk::eval {

struct RecordConfig {
  /// The recording to write (.db); required.
  std::string output;
  /// Replace an existing file instead of failing.
  bool overwrite = false;
  /// Stop after this many wall seconds (0 = no limit).
  double duration_s = 0.0;
  /// Record this many v2x/clock ticks, then stop at the next tick or when the domain
  /// has been quiet for idle_s (0 = no limit).
  std::uint64_t ticks = 0;
  /// With `ticks`: quiet time after the last tick [s].
  double idle_s = 2.0;
  /// Topics beyond default_recorded_topics(), as "TOPIC=Type" (v2x/risk_map_b=RiskMap).
  std::vector<std::string> topics;
  /// Scenario name stored in run_metadata.
  std::string scenario;
  /// Longest time a received message stays uncommitted [ms].
  double commit_interval_ms = 250.0;
  /// Report every tick on v2x/status as this node (world lock-step peer), so a run is
  /// recorded whole however slow discovery or the disk is; "" = no reports.
  std::string report_as;
  /// Node name of the recorder's DDS participant.
  std::string node_name = "recorder";
  /// Subscribe transient-local (recorder_qos): record a replay or latched topics whole,
  /// whatever the discovery order; matches transient-local publishers only.
  bool transient_local = false;
  /// Further run_metadata entries, "KEY=VALUE" (the value may hold '='): a run's labels
  /// for `cooperrisk eval` (perception, predictor, plan_variants, closed_loop, run_config;
  /// recorded_run.hpp), as `cooperrisk deploy` writes them.
  std::vector<std::string> metadata;

  template <class V>
  void visit_config(V& v) {
    v.required("output", output, "the recording to write (.db)");
    v("overwrite", overwrite, "replace an existing output file");
    v("duration_s", duration_s, "stop after this many wall seconds (0 = no limit)");
    v("ticks", ticks, "record this many v2x/clock ticks, then stop (0 = no limit)");
    v("idle_s", idle_s, "with ticks: quiet time after the last tick [s]");
    v("topics", topics, "extra topics as TOPIC=Type (e.g. v2x/risk_map_b=RiskMap)");
    v("scenario", scenario, "scenario name stored in run_metadata");
    v("commit_interval_ms", commit_interval_ms, "longest time a message stays uncommitted [ms]");
    v("report_as", report_as, "report every tick as this lock-step node; empty = none");
    v("node_name", node_name, "DDS participant name of the recorder");
    v("transient_local", transient_local,
      "subscribe transient-local: a replay recorded whole; matches only such publishers");
    v("metadata", metadata, "extra run_metadata entries as KEY=VALUE (a run's labels)");
  }
};

/// Checks ranges and required values; nullopt when fine, else "<key>: <problem>".
[[nodiscard]] std::optional<std::string> validate(const RecordConfig& config);

/// default_recorded_topics() followed by `config.topics` (duplicates dropped). The
/// error names the bad "TOPIC=Type" item.
[[nodiscard]] Result<std::vector<RecordedTopic>> recorded_topics(const RecordConfig& config);

/// The run_metadata of a recording made by this process: `tool_version`, `bus_kind`,
/// the config's scenario, this process's command line (/proc/self/cmdline, arguments
/// separated by spaces) and `dds_domain`.
[[nodiscard]] RunMetadata process_metadata(const std::string& tool_version,
                                           const std::string& bus_kind,
                                           const RecordConfig& config, std::uint32_t dds_domain);

/// RecordingWriter::create() with the config's output, overwrite and commit interval.
[[nodiscard]] Result<std::unique_ptr<RecordingWriter>> create_recording(
    const RecordConfig& config, const RunMetadata& metadata, const Clock& wall_clock);

/// What a run did (also the progress snapshots).
struct RecordSummary {
  std::uint64_t messages = 0;
  std::uint64_t ticks = 0;
  std::uint64_t failed = 0;  ///< writes that failed
  double seconds = 0.0;      ///< wall time of the run
  /// "signal" (the caller's stop), "duration", "ticks" or "write error".
  std::string stopped_by;
  std::vector<TopicCount> counts;
  bool closed = false;  ///< the recording was closed cleanly (closed_cleanly = 1)
  /// The first recorder or writer error, "" when none.
  std::string error;
  /// Exit status of a recording process: closed, nothing failed, no write error.
  [[nodiscard]] bool ok() const { return closed && failed == 0 && stopped_by != "write error"; }
};

/// The summary as one JSON object ({"output", "messages", "ticks", "failed", "seconds",
/// "stopped_by", "closed", "topics": {topic: messages}}).
[[nodiscard]] std::string summary_json(const RecordSummary& summary, const std::string& output);
/// The summary as a table: a headline and one line per topic.
[[nodiscard]] std::string summary_table(const RecordSummary& summary, const std::string& output);

class RecordSession {
 public:
  /// Subscribes `topics` on `bus` into `writer` (and, with report_as, the lock-step
  /// reports). `bus` must outlive the session. Throws std::invalid_argument for a
  /// non-portable topic name.
  RecordSession(bus::Bus& bus, std::unique_ptr<RecordingWriter> writer,
                std::vector<RecordedTopic> topics, const RecordConfig& config);
  ~RecordSession();
  RecordSession(const RecordSession&) = delete;
  RecordSession& operator=(const RecordSession&) = delete;

  /// Records until `keep_running()` turns false, or the config's duration or ticks, or
  /// a write error; then waits (up to 2 s) for the last lock-step report to be
  /// acknowledged and closes the recording. `progress` is called about every
  /// `progress_interval` with a snapshot. Call once.
  RecordSummary run(const std::function<bool()>& keep_running,
                    const std::function<void(const RecordSummary&)>& progress = {},
                    std::chrono::nanoseconds progress_interval = std::chrono::seconds(2));

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace cooperrisk::eval
