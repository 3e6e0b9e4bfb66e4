// cooperrisk-recorder: the recorder role of a deployment. Records every topic of its DDS
// domain into a SQLite recording (README.md) until its config's limits or SIGINT/SIGTERM,
// then closes the recording cleanly (run_metadata closed_cleanly = 1). The recording loop
// is `cooperrisk record`'s (record_session.hpp); this is its config-file front end.
// Process contract (options, ready line, signals, exit codes): cooperrisk/cli/node_process.hpp.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cooperrisk/cli/node_process.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/eval/record_session.hpp"

#ifndef COOPERRISK_VERSION
#define COOPERRISK_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace cooperrisk;
  constexpr const char* kProgram = "cooperrisk-recorder";
  CLI::App app{"cooperrisk-recorder: records every topic of the domain into a SQLite database"};
  cli::NodeOptions options;
  bool json = false;
  cli::add_node_options(app, options, "recorder YAML (output, topics, limits, report_as)", true);
  app.add_flag("--json", json, "the summary as one JSON object instead of the table");
  CLI11_PARSE(app, argc, argv);

  return cli::run_guarded(kProgram, [&] {
    cli::StopSignal stop(options.timeout_s);
    const std::string& source = options.config_file;
    auto config = config::load_file<eval::RecordConfig>(source);
    config.output = cli::path_beside(source, config.output);
    if (auto e = eval::validate(config)) throw std::invalid_argument(source + ": " + *e);
    auto topics = eval::recorded_topics(config);
    if (!topics) throw std::invalid_argument(source + ": topics: " + topics.error());
    const bus::DdsConfig dds = cli::load_dds_config(options);
    if (options.check_config) {
      cli::report_config_ok(kProgram, options);
      return cli::kExitOk;
    }
    SystemClock clock;
    auto writer = eval::create_recording(
        config,
        eval::process_metadata(std::string("cooperrisk ") + COOPERRISK_VERSION,
                               options.bus_name, config, dds.domain_id),
        clock);
    if (!writer) {
      throw std::invalid_argument(source + ": output: " + writer.error() +
                                  (config.overwrite ? "" : " (overwrite: true replaces it)"));
    }
    auto bus = cli::make_node_bus(options, dds, config.node_name, clock);
    eval::RecordSession session(*bus, std::move(*writer), std::move(*topics), config);
    cli::report_ready(kProgram, config.node_name, options, dds);
    const eval::RecordSummary summary = session.run([&] { return stop.keep_running(); });
    std::cout << (json ? eval::summary_json(summary, config.output) + "\n"
                       : eval::summary_table(summary, config.output));
    if (!summary.error.empty()) std::cerr << kProgram << ": " << summary.error << "\n";
    return summary.ok() ? cli::kExitOk : cli::kExitFailure;
  });
}
