// The `cooperrisk` command line: sub-commands are registered from tools/src.

#include <iostream>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "cooperrisk/core/config_error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cooperrisk: cooperative perception, prediction, risk maps and planning over DDS"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "cooperrisk 0.1.0");
  int exit_code = 0;
  cooperrisk::tools::add_demo_command(app, exit_code);
  cooperrisk::tools::add_bench_command(app, exit_code);
  cooperrisk::tools::add_config_command(app, exit_code);
  cooperrisk::tools::add_watch_command(app, exit_code);
  cooperrisk::tools::add_predict_eval_command(app, exit_code);
  cooperrisk::tools::add_render_command(app, exit_code);
  cooperrisk::tools::add_plan_eval_command(app, exit_code);
  cooperrisk::tools::add_record_command(app, exit_code);
  cooperrisk::tools::add_replay_command(app, exit_code);
  cooperrisk::tools::add_run_command(app, exit_code);
  cooperrisk::tools::add_eval_command(app, exit_code);
  cooperrisk::tools::add_sweep_command(app, exit_code);
  cooperrisk::tools::add_train_command(app, exit_code);
  cooperrisk::tools::add_launch_command(app, exit_code);
  cooperrisk::tools::add_deploy_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const cooperrisk::config::ConfigError& e) {
    std::cerr << "cooperrisk: config error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cooperrisk: error: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}
