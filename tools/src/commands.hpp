#pragma once
// Sub-commands of the `cooperrisk` command line, each registered on the app.

namespace CLI {
class App;
}

namespace cooperrisk::tools {

/// `cooperrisk demo`: the main job (grows with the pipeline).
void add_demo_command(CLI::App& app, int& exit_code);
/// `cooperrisk bench bus`, and the hidden `cooperrisk echo` process of demo and bench.
void add_bench_command(CLI::App& app, int& exit_code);
/// `cooperrisk watch`: the world's clock and ground truth; lock-step participant.
void add_watch_command(CLI::App& app, int& exit_code);
/// `cooperrisk config defaults|check`.
void add_config_command(CLI::App& app, int& exit_code);
void add_predict_eval_command(CLI::App& app, int& exit_code);  ///< `cooperrisk predict-eval`
void add_render_command(CLI::App& app, int& exit_code);  ///< `cooperrisk render`: risk-map PNGs
/// `cooperrisk plan-eval`: risk-aware vs risk-blind MPC, CR and closed-loop driving.
void add_plan_eval_command(CLI::App& app, int& exit_code);
/// `cooperrisk record`: every topic into a SQLite recording (eval/recorder).
void add_record_command(CLI::App& app, int& exit_code);
/// `cooperrisk replay`: a recording published again with its original timing.
void add_replay_command(CLI::App& app, int& exit_code);
/// `cooperrisk run CONFIG`: one experiment from a YAML run config.
void add_run_command(CLI::App& app, int& exit_code);
/// `cooperrisk eval RECORDING`: a run's metrics from its recording.
void add_eval_command(CLI::App& app, int& exit_code);
/// `cooperrisk sweep CONFIG`: Table 1 and the Figure-4 noise/delay study, in parallel.
void add_sweep_command(CLI::App& app, int& exit_code);
/// `cooperrisk train ...`: runs the libtorch training tool cooperrisk-train.
void add_train_command(CLI::App& app, int& exit_code);
/// `cooperrisk launch DEPLOYMENT.yaml`: starts and supervises a deployment's processes.
void add_launch_command(CLI::App& app, int& exit_code);
/// `cooperrisk deploy`: a run config as a deployment of one process per node.
void add_deploy_command(CLI::App& app, int& exit_code);

}  // namespace cooperrisk::tools
