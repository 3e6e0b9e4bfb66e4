// `cooperrisk sweep CONFIG --output DIR`: the paper's Table 1 (perception x predictor,
// with planners) and Figure 4 (EPA vs position noise, heading noise and delay, per
// predictor) on the project's scenarios (eval/sweep.hpp). Every run is its own
// `cooperrisk run` process, up to `jobs` at a time, so a run that fails (error or crash)
// is reported and the sweep goes on. Outputs in DIR: table1.md, table1.csv, figure4.csv,
// figure4.png, sweep.json (every run's row or error) and runs/<id>/ (input.yaml, log.txt,
// metrics.json, report.md).
#include <CLI/CLI.hpp>
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/eval/line_chart.hpp"
#include "cooperrisk/eval/png.hpp"
#include "cooperrisk/eval/sweep.hpp"
#include "progress_bar.hpp"
#include "subprocess.hpp"

namespace cooperrisk::tools {
namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  std::string config;
  std::string output = "out/sweep";
  std::size_t jobs = 0;  // 0 = the config's
  double run_timeout_s = 1800.0;
  bool dry_run = false;
};

std::string last_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

struct Running {
  std::size_t index;
  std::unique_ptr<Subprocess> process;
  std::chrono::steady_clock::time_point started;
};

// Runs every sweep run as a `cooperrisk run` child, `jobs` at a time.
std::vector<eval::SweepOutcome> run_all(const std::vector<eval::SweepRun>& runs,
                                        const fs::path& dir, std::size_t jobs, double timeout_s) {
  std::vector<eval::SweepOutcome> outcomes(runs.size());
  const std::string self = self_executable();
  std::deque<std::size_t> pending;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    outcomes[i].run = &runs[i];
    const fs::path run_dir = dir / "runs" / runs[i].id;
    fs::create_directories(run_dir);
    fs::remove(run_dir / "metrics.json");
    std::ofstream(run_dir / "input.yaml") << config::to_yaml(runs[i].config);
    pending.push_back(i);
  }
  ProgressBar bar(runs.size());
  std::vector<Running> running;
  std::size_t done = 0;
  const auto finish = [&](const Running& r, int code) {
    eval::SweepOutcome& out = outcomes[r.index];
    const fs::path run_dir = dir / "runs" / runs[r.index].id;
    if (code == 0) {
      std::ifstream in(run_dir / "metrics.json");
      const nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
      if (!m.is_discarded() && m.contains("runs") && !m["runs"].empty()) {
        out.row = m["runs"][0];
      } else {
        out.error = "no metrics.json";
      }
    } else {
      const std::string why = last_line(run_dir / "log.txt");
      out.error = (code > 128 ? "killed by signal " + std::to_string(code - 128)
                              : "exit " + std::to_string(code)) +
                  (why.empty() ? "" : ": " + why);
    }
    if (!out.error.empty())
      std::cerr << "\rcooperrisk sweep: run " << runs[r.index].id << " failed: " << out.error
                << "\n";
    ++done;
  };
  while (!pending.empty() || !running.empty()) {
    while (!pending.empty() && running.size() < jobs) {
      const std::size_t i = pending.front();
      pending.pop_front();
      const fs::path run_dir = dir / "runs" / runs[i].id;
      // stdout and stderr of the child into its log.txt
      std::vector<std::string> argv{"/bin/sh",
                                    "-c",
                                    "exec \"$0\" \"$@\" > \"$COOPERRISK_RUN_LOG\" 2>&1",
                                    self,
                                    "run",
                                    (run_dir / "input.yaml").string(),
                                    "--output",
                                    run_dir.string(),
                                    "--no-figures"};
      try {
        running.push_back(
            {i,
             std::make_unique<Subprocess>(
                 argv,
                 Subprocess::Options{
                     {"COOPERRISK_RUN_LOG=" + (run_dir / "log.txt").string()}, false, false}),
             std::chrono::steady_clock::now()});
      } catch (const std::exception& e) {
        outcomes[i].error = e.what();
        ++done;
      }
    }
    for (auto it = running.begin(); it != running.end();) {
      std::optional<int> code = it->process->wait_for(std::chrono::milliseconds(20));
      if (!code &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - it->started).count() >
              timeout_s) {
        it->process->terminate();
        outcomes[it->index].error = "timed out after " + std::to_string(timeout_s) + " s";
        ++done;
        it = running.erase(it);
        continue;
      }
      if (code) {
        finish(*it, *code);
        it = running.erase(it);
      } else {
        ++it;
      }
    }
    bar.show(std::min(done, runs.size() - 1), running.empty() ? "" : runs[running.front().index].id,
             "running", static_cast<double>(done) / static_cast<double>(runs.size()));
  }
  bar.finish();
  return outcomes;
}

// Figure 4: one panel per impairment, one line of EPA per predictor.
eval::Raster figure4_plot(const std::vector<eval::SweepOutcome>& outcomes) {
  struct Axis {
    const char* key;
    const char* title;
    const char* x_label;
    double scale;  // level -> plotted unit
  };
  static constexpr Axis kAxes[] = {
      {"position_noise_m", "EPA vs position noise", "position noise std dev [m]", 1.0},
      {"heading_noise_deg", "EPA vs heading noise", "heading noise std dev [deg]", 1.0},
      {"delay_s", "EPA vs delay", "V2X delay [ms]", 1000.0}};
  std::vector<eval::LineChart> charts;
  for (const Axis& axis : kAxes) {
    eval::LineChart chart{axis.title, axis.x_label, "EPA", {}, std::nullopt};
    std::map<std::string, std::vector<std::pair<double, double>>> by_predictor;
    std::vector<std::string> order;
    for (const eval::SweepOutcome& o : outcomes) {
      if (o.run->study != "figure4") continue;
      for (const eval::SweepRun::Point& p : o.run->points) {
        if (p.axis != axis.key) continue;
        const std::string& predictor = o.run->config.predictor;
        if (!by_predictor.count(predictor)) order.push_back(predictor);
        const nlohmann::json epa =
            o.row.is_object() ? o.row.value("epa", nlohmann::json()) : nullptr;
        by_predictor[predictor].push_back(
            {p.level * axis.scale,
             epa.is_number() ? epa.get<double>() : std::numeric_limits<double>::quiet_NaN()});
      }
    }
    for (const std::string& predictor : order) {
      auto points = by_predictor[predictor];
      std::sort(points.begin(), points.end());
      chart.series.push_back({predictor, points});
    }
    if (!chart.series.empty()) charts.push_back(std::move(chart));
  }
  eval::ChartStyle style;
  style.width = 560;
  style.height = 420;
  return eval::render_line_charts(charts, style);
}

int run_sweep(const SweepOptions& o) {
  eval::RunConfig base;
  eval::SweepConfig sweep;
  std::vector<eval::SweepRun> runs;
  try {
    sweep = eval::load_sweep_config(o.config, base);
    runs = eval::expand_sweep(sweep, base);
  } catch (const std::exception& e) {
    std::cerr << "cooperrisk sweep: " << o.config << ": " << e.what() << "\n";
    return 2;
  }
  if (runs.empty()) {
    std::cerr << "cooperrisk sweep: " << o.config << ": no runs (table1 and figure4 are empty)\n";
    return 2;
  }
  std::size_t jobs = o.jobs > 0 ? o.jobs : sweep.jobs;
  if (jobs == 0) jobs = std::max(1U, std::thread::hardware_concurrency());
  if (o.dry_run) {
    for (const eval::SweepRun& r : runs) std::cout << r.id << "\n";
    std::cout << runs.size() << " runs, " << jobs << " at a time\n";
    return 0;
  }
  const fs::path dir(o.output);
  fs::create_directories(dir);
  std::cerr << "cooperrisk sweep: " << runs.size() << " runs, " << jobs << " at a time -> "
            << dir.string() << "\n";
  const auto started = std::chrono::steady_clock::now();
  const std::vector<eval::SweepOutcome> outcomes = run_all(runs, dir, jobs, o.run_timeout_s);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  std::size_t failed = 0;
  nlohmann::json all = {{"config", o.config}, {"jobs", jobs}, {"wall_s", wall_s}};
  all["runs"] = nlohmann::json::array();
  for (const eval::SweepOutcome& out : outcomes) {
    nlohmann::json points = nlohmann::json::array();
    for (const auto& p : out.run->points) points.push_back({{"axis", p.axis}, {"level", p.level}});
    all["runs"].push_back(
        {{"id", out.run->id},
         {"study", out.run->study},
         {"points", points},
         {"metrics", out.row},
         {"error", out.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(out.error)}});
    failed += out.error.empty() ? 0 : 1;
  }
  all["failed"] = failed;
  std::ofstream(dir / "sweep.json") << all.dump(2) << "\n";
  const bool has_table1 = !sweep.table1.perception.empty();
  const bool has_figure4 =
      std::any_of(runs.begin(), runs.end(), [](const auto& r) { return r.study == "figure4"; });
  if (has_table1) {
    std::ofstream(dir / "table1.csv") << eval::table1_csv(outcomes);
    std::ofstream(dir / "table1.md") << eval::table1_markdown(outcomes);
    std::cout << "Table 1 (" << dir.string() << "/table1.md):\n" << eval::table1_markdown(outcomes);
  }
  if (has_figure4) {
    std::ofstream(dir / "figure4.csv") << eval::figure4_csv(outcomes);
    if (const auto e = eval::write_png(dir / "figure4.png", figure4_plot(outcomes))) {
      std::cerr << "cooperrisk sweep: " << *e << "\n";
      return 1;
    }
    std::cout << "Figure 4: " << (dir / "figure4.csv").string() << ", "
              << (dir / "figure4.png").string() << "\n";
  }
  std::cout << runs.size() - failed << "/" << runs.size() << " runs ok in " << std::fixed
            << std::setprecision(0) << wall_s << " s";
  if (failed > 0) std::cout << "; " << failed << " failed (sweep.json, runs/<id>/log.txt)";
  std::cout << "\n";
  return failed > 0 ? 1 : 0;
}

}  // namespace

void add_sweep_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SweepOptions>();
  auto* cmd = app.add_subcommand(
      "sweep",
      "Table 1 (perception x predictor) and Figure 4 (EPA vs noise and delay), in parallel");
  cmd->footer(
      "The sweep file's keys and defaults: cooperrisk config defaults sweep\n"
      "Example: cooperrisk sweep deploy/experiments/paper_sweep.yaml --output out/sweep");
  cmd->add_option("config", o->config, "sweep config (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->output, "output directory")->capture_default_str();
  cmd->add_option("-j,--jobs", o->jobs,
                  "runs at the same time (default: the config's, else one per core)");
  cmd->add_option("--run-timeout", o->run_timeout_s,
                  "seconds after which a run is stopped and failed")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--dry-run", o->dry_run, "list the runs and exit");
  cmd->callback([o, &exit_code] { exit_code = run_sweep(*o); });
}

}  // namespace cooperrisk::tools
