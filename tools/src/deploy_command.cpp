// `cooperrisk deploy RUN_CONFIG --output DIR`: the run of a run config as a deployment of
// one process per node, for `cooperrisk launch`. DIR gets the role configs of exactly the
// nodes `cooperrisk run` runs in one process (eval::pipeline_node_configs and
// eval::planning_node_configs: the same source), the scenario they share, a recorder, and
// DIR/deployment.yaml with the world in sim-time lock-step with every node. Then
//   cooperrisk launch DIR/deployment.yaml
//   cooperrisk eval DIR/recording.db --output DIR
// give the metrics.json of the in-process run (docs/deployment.md, "A run across
// processes").
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "commands.hpp"
#include "cooperrisk/core/config.hpp"
#include "cooperrisk/eval/record_session.hpp"
#include "cooperrisk/eval/recorded_run.hpp"
#include "cooperrisk/sim/world_process_config.hpp"
#include "deployment.hpp"
#include "run_report.hpp"

namespace cooperrisk::tools {
namespace {

namespace fs = std::filesystem;

struct DeployOptions {
  std::string config;
  std::string output;
  std::string vendors = "cyclone";
  std::optional<std::uint32_t> domain;
  double timeout_s = 0.0;  // 0 = from the run's length
  bool netns = false;
  std::string security;  // PKI directory of deploy/security/make_pki.sh; empty = off
  bool wall_time = false;
  double real_time_factor = 1.0;  // with wall_time: sim seconds per wall second
  bool force = false;
};

/// The rig's network (deploy/netns/rig.sh): the bridge in the root namespace (the
/// launcher's address) and one address per process namespace.
constexpr const char* kRigBridge = "crbr0";
constexpr const char* kRigNetwork = "10.77.0.";
constexpr int kRigPrefix = 24;
constexpr int kRigFirstHost = 10;
constexpr std::size_t kRigMaxProcesses = 240;
/// Lock-step across processes: once the world has discovered every node, it waits this
/// long before tick 0 for the nodes to discover each other (WorldNodeConfig) [s]. Measured
/// on loopback, 12 Fast DDS processes: 0.5-1.5 s of tick-0 resends after a 1 s settle.
constexpr double kLockStepSettleS = 2.0;
/// Wall time: the launcher stops the processes this long after the run's duration [s].
constexpr double kWallTimeGraceS = 10.0;

/// The DDS profile of one rig host: unicast discovery of every rig address, multicast
/// off, bound to the host's own address, no shared memory (as between hosts).
bus::DdsConfig rig_profile(std::uint32_t domain, const std::vector<std::string>& peers,
                           const std::string& own_address) {
  bus::DdsConfig c;
  c.domain_id = domain;
  c.network_interface = own_address;
  c.multicast = false;
  c.peers = peers;
  c.shared_memory = false;
  return c;
}

/// The vendor of a role: one for all, or "mixed": the world, the agents and the fusion
/// server on Cyclone, the risk service, the planners and the recorder on Fast DDS. Data
/// then flows only from Cyclone to Fast DDS (and within a vendor): the first sample of a
/// new Fast DDS writer to a Cyclone reader can be lost (docs/decisions/0003), and a lost
/// detection, map or plan would change the run; lost lock-step reports are re-sent.
bus::BusKind vendor_of(const std::string& vendors, Role role) {
  if (vendors == "fastdds") return bus::BusKind::kFastDds;
  if (vendors == "cyclone") return bus::BusKind::kCyclone;
  const bool upstream = role == Role::kWorld || role == Role::kAgent || role == Role::kFusionServer;
  return upstream ? bus::BusKind::kCyclone : bus::BusKind::kFastDds;
}

/// The DDS Security identity of a process: deploy/security/make_pki.sh's ROLE[:ID]
/// (its directory is ROLE or ROLE_ID). Agents and planners have their own, bound to
/// the partition of their id; the recorder and the launcher read as observers.
std::string identity_of(Role role, const std::string& id) {
  switch (role) {
    case Role::kAgent:
      return "agent:" + id;
    case Role::kPlanner:
      return "planner:" + id;
    case Role::kFusionServer:
      return "fusion";
    case Role::kRiskService:
      return "risk";
    case Role::kWorld:
      return "world";
    case Role::kRecorder:
      break;
  }
  return "observer";
}

std::string identity_directory(const std::string& identity) {
  std::string name = identity;
  std::replace(name.begin(), name.end(), ':', '_');
  return name;
}

/// The security files of `identity` in the PKI directory `pki` (make_pki.sh's layout).
bus::DdsSecurityConfig pki_files(const fs::path& pki, const std::string& identity) {
  const fs::path own = pki / identity_directory(identity);
  bus::DdsSecurityConfig s;
  s.identity_ca = (pki / "ca" / "identity_ca.pem").string();
  s.identity_certificate = (own / "cert.pem").string();
  s.private_key = (own / "key.pem").string();
  s.permissions_ca = (pki / "ca" / "permissions_ca.pem").string();
  s.governance = (pki / "governance.p7s").string();
  s.permissions = (own / "permissions.p7s").string();
  return s;
}

/// Throws naming the make_pki.sh command that creates what `identities` lack in `pki`.
void require_pki(const fs::path& pki, const std::set<std::string>& identities) {
  std::vector<std::string> missing;
  for (const auto& identity : identities) {
    bool complete = true;
    const auto files = pki_files(pki, identity);
    for (const std::string* f : {&files.identity_ca, &files.identity_certificate,
                                 &files.private_key, &files.permissions_ca, &files.governance,
                                 &files.permissions}) {
      complete = complete && fs::exists(*f);
    }
    if (!complete) missing.push_back(identity);
  }
  if (missing.empty()) return;
  std::string command = "deploy/security/make_pki.sh " + pki.string();
  for (const auto& identity : missing) command += " " + identity;
  throw std::runtime_error("--security " + pki.string() + ": no complete identity for " +
                           std::to_string(missing.size()) + " of the deployment's " +
                           std::to_string(identities.size()) + " identities; create them with\n  " +
                           command);
}

template <class T>
void write_config(const fs::path& file, const T& value, const std::string& what) {
  std::ofstream out(file);
  out << "# " << what << " (written by cooperrisk deploy; paths relative to this file)\n"
      << config::to_yaml(value);
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
}

int run_deploy(const DeployOptions& o) {
  eval::RunConfig config;
  try {
    config = eval::load_run_config(o.config);
  } catch (const std::exception& e) {
    std::cerr << "cooperrisk deploy: " << e.what() << "\n";
    return 2;
  }
  if (!o.security.empty() && o.vendors == "mixed") {
    std::cerr << "cooperrisk deploy: --security with --vendors mixed: secured Fast DDS <-> "
                 "Cyclone handshakes fail in one direction (Cyclone 0.10 cannot read Fast DDS "
                 "2.9's DH key; docs/security.md); use --vendors cyclone or fastdds\n";
    return 2;
  }
  const fs::path dir(o.output);
  if (fs::exists(dir / "deployment.yaml") && !o.force) {
    std::cerr << "cooperrisk deploy: " << (dir / "deployment.yaml").string()
              << " exists (--force replaces the deployment)\n";
    return 2;
  }
  try {
    // A DDS bus: the planners then wait for their tick's own map (run_config.cpp).
    config.bus = vendor_of(o.vendors, Role::kPlanner);
    const std::uint32_t domain =
        o.domain.value_or(100U + static_cast<std::uint32_t>(::getpid()) % 100U);
    RunSetup setup = prepare_run(config, domain);
    setup.summary["bus"] = o.vendors;  // the run config's facts in the recording
    const eval::PipelineSettings pipeline = eval::planning_pipeline(setup.settings);
    const eval::PipelineNodeConfigs perception =
        eval::pipeline_node_configs(pipeline, pipeline.scenario);
    const eval::PlanningNodeConfigs planning =
        eval::planning_node_configs(setup.settings, eval::scenario_cavs(pipeline.scenario));
    const auto ticks = std::max<std::uint64_t>(
        1, static_cast<std::uint64_t>(std::lround(config.duration_s * perception.world.rate_hz)));
    const double wall_duration_s =
        o.wall_time ? config.duration_s / o.real_time_factor : config.duration_s;
    const double timeout_s = o.timeout_s > 0.0 ? o.timeout_s : 120.0 + 5.0 * wall_duration_s;
    fs::create_directories(dir);

    // The scenario every process loads: the run config's file as it is, or a copy with
    // the seed override applied (and the embedded default written out).
    std::string scenario = "scenario.yaml";
    if (!config.scenario.empty() && !config.seed) {
      scenario = fs::absolute(config.scenario).lexically_normal().string();
    } else {
      write_config(dir / scenario, pipeline.scenario, "the run's scenario");
    }

    DeploymentFile deployment;
    deployment.domain = domain;
    deployment.loopback = true;
    // The launcher watches like the recorder, on its vendor (a secured launcher on the
    // other vendor would need the cross-vendor handshake that fails one way).
    deployment.monitor_bus = vendor_of(o.vendors, Role::kRecorder);
    deployment.ready_timeout_s = timeout_s;
    const std::vector<std::string> tick_args = {"--ticks", std::to_string(ticks), "--timeout",
                                                format_number(timeout_s)};
    std::vector<std::string> identities;  // per process, for --security
    const auto add = [&](const std::string& name, Role role, bool with_ticks,
                         const std::string& id = {}) {
      identities.push_back(identity_of(role, id));
      ProcessSpec p;
      p.name = name;
      p.role = role;
      p.config = name + ".yaml";
      p.bus = vendor_of(o.vendors, role);
      const std::vector<std::string> timeout_args = {"--timeout", format_number(timeout_s)};
      p.args = with_ticks && !o.wall_time ? tick_args : timeout_args;
      deployment.processes.push_back(std::move(p));
    };

    eval::RecordConfig recorder;
    recorder.output = "recording.db";
    recorder.overwrite = true;
    recorder.ticks = ticks;
    recorder.report_as = o.wall_time ? "" : "recorder";
    recorder.scenario = setup.labels.scenario;
    for (std::size_t i = 1; i < setup.settings.variants.size(); ++i)
      recorder.topics.push_back(eval::variant_plan_topic(setup.settings.variants, i) + "=Plan");
    for (const auto& [key, value] :
         eval::run_metadata_of(setup.labels, config.closed_loop, setup.summary)) {
      if (key != "scenario") recorder.metadata.push_back(key + "=" + value);
    }
    write_config(dir / "recorder.yaml", recorder, "the recorder");
    add("recorder", Role::kRecorder, false);

    for (agents::AgentNodeConfig a : perception.agents) {
      a.scenario = scenario;
      write_config(dir / (a.agent_id + ".yaml"), a, "agent " + a.agent_id);
      add(a.agent_id, Role::kAgent, true, a.agent_id);
    }
    for (fusion::FusionNodeConfig f : perception.fusions) {
      f.scenario = scenario;  // its buildings block views in the plausibility check
      if (o.wall_time) f.wait_for.clear();
      write_config(dir / (f.node_name + ".yaml"), f, "the fusion server");
      add(f.node_name, Role::kFusionServer, true);
    }
    risk::RiskNodeConfig risk = planning.risk;
    risk.scenario = scenario;
    if (o.wall_time) risk.wait_for.clear();
    write_config(dir / (risk.node_name + ".yaml"), risk, "the risk service");
    add(risk.node_name, Role::kRiskService, true);
    std::vector<std::string> lock_step = perception.world.lock_step_nodes;
    lock_step.push_back(risk.node_name);
    for (planner::PlannerNodeConfig p : planning.planners) {
      p.scenario = scenario;
      if (o.wall_time) p.wait_for.clear();
      write_config(dir / (p.node_name + ".yaml"), p, "planner of " + p.ego_id);
      add(p.node_name, Role::kPlanner, true, p.ego_id);
      lock_step.push_back(p.node_name);
    }
    if (o.wall_time) {
      lock_step.clear();
    } else {
      lock_step.push_back(recorder.report_as);
    }

    sim::WorldProcessConfig world;
    world.scenario = scenario;
    // The world process publishes the ticks at t = 0 .. duration_s inclusive; a run of
    // duration_s has `ticks` ticks, t = 0 .. duration_s - 0.1 (run_pipeline).
    world.world = perception.world;
    world.duration_s = static_cast<double>(ticks - 1) / world.world.rate_hz;
    world.world.lock_step_nodes = lock_step;
    world.world.lock_step_timeout_s = timeout_s;
    world.world.lock_step_settle_s = kLockStepSettleS;
    if (o.wall_time) {
      // At 10 Hz on the system clock (times real_time_factor); the launcher stops every
      // process a little after the world's last tick.
      world.real_time_factor = o.real_time_factor;
      deployment.duration_s = wall_duration_s + kWallTimeGraceS;
    }
    write_config(dir / "world.yaml", world, "the world, in lock-step with every node");
    add("world", Role::kWorld, false);

    // DDS Security: every process, and the launcher, with its identity's files.
    const fs::path pki = o.security.empty() ? fs::path() : fs::absolute(o.security);
    if (!o.security.empty()) {
      std::set<std::string> needed(identities.begin(), identities.end());
      needed.insert(identity_of(Role::kRecorder, {}));  // the launcher
      require_pki(pki, needed);
    }
    const auto secured = [&](bus::DdsConfig profile, const std::string& identity) {
      if (!o.security.empty()) profile.security = pki_files(pki, identity);
      return profile;
    };
    if (!o.netns && !o.security.empty()) {
      // On loopback (the launcher's --loopback applies on top of these profiles).
      bus::DdsConfig profile;
      profile.domain_id = domain;
      deployment.dds = "dds_launcher.yaml";
      write_config(dir / deployment.dds, secured(profile, identity_of(Role::kRecorder, {})),
                   "the launcher's DDS profile (security)");
      for (std::size_t i = 0; i < deployment.processes.size(); ++i) {
        ProcessSpec& p = deployment.processes[i];
        p.dds = "dds_" + p.name + ".yaml";
        write_config(dir / p.dds, secured(profile, identities[i]),
                     "the DDS profile of " + p.name + " (security: " + identities[i] + ")");
      }
    }
    if (o.netns) {
      // One network namespace per process (deploy/netns/rig.sh PLAN): unicast peers.
      if (deployment.processes.size() > kRigMaxProcesses)
        throw std::runtime_error("--netns: more than 240 processes");
      const std::string bridge_address = std::string(kRigNetwork) + "1";
      std::vector<std::string> peers{bridge_address};
      for (std::size_t i = 0; i < deployment.processes.size(); ++i)
        peers.push_back(kRigNetwork + std::to_string(kRigFirstHost + i));
      std::ofstream plan(dir / "netns.tsv");
      plan << "# The rig of deployment.yaml: deploy/netns/rig.sh run "
           << (dir / "netns.tsv").string()
           << " -- cooperrisk launch " << (dir / "deployment.yaml").string() << "\n"
           << "bridge " << kRigBridge << " " << bridge_address << "/" << kRigPrefix << "\n";
      deployment.loopback = false;
      deployment.dds = "dds_launcher.yaml";
      write_config(dir / deployment.dds,
                   secured(rig_profile(domain, peers, bridge_address), identity_of(Role::kRecorder, {})),
                   "the launcher's DDS profile on the rig's bridge");
      for (std::size_t i = 0; i < deployment.processes.size(); ++i) {
        ProcessSpec& p = deployment.processes[i];
        p.net_namespace = "cr-" + p.name;
        p.dds = "dds_" + p.name + ".yaml";
        write_config(dir / p.dds, secured(rig_profile(domain, peers, peers[i + 1]), identities[i]),
                     "the DDS profile of " + p.name + " in its namespace");
        plan << "ns " << p.net_namespace << " " << peers[i + 1] << "/" << kRigPrefix << "\n";
      }
      if (!plan) throw std::runtime_error((dir / "netns.tsv").string() + ": cannot write");
    }
    const std::string launch =
        (o.netns ? "deploy/netns/rig.sh run " + (dir / "netns.tsv").string() + " -- "
                 : std::string()) +
        "cooperrisk launch " + (dir / "deployment.yaml").string();
    const std::string score =
        "cooperrisk eval " + (dir / "recording.db").string() + " --output " + dir.string();
    {
      std::ofstream out(dir / "deployment.yaml");
      out << "# The run of " << fs::absolute(o.config).lexically_normal().string()
          << " as one process per node\n# (cooperrisk deploy, vendors: " << o.vendors
          << "). Run it, then score the recording:\n#   " << launch << "\n#   " << score << "\n"
          << config::to_yaml(deployment);
      if (!out) throw std::runtime_error((dir / "deployment.yaml").string() + ": cannot write");
    }
    // The file as written must load as a deployment (paths, names, profiles).
    (void)load_deployment(dir / "deployment.yaml");
    std::cout << "wrote " << (dir / "deployment.yaml").string() << ": "
              << deployment.processes.size() << " processes on " << o.vendors << ", domain "
              << domain << ", " << ticks
              << (o.wall_time ? " ticks in wall time" : " ticks in lock-step")
              << (o.netns ? ", one network namespace each" : "")
              << (o.security.empty() ? "" : ", DDS Security on") << "\nrun and score it:\n  "
              << launch << "\n  " << score << "\n";
  } catch (const config::ConfigError& e) {
    std::cerr << "cooperrisk deploy: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cooperrisk deploy: " << o.config << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void add_deploy_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<DeployOptions>();
  auto* cmd = app.add_subcommand(
      "deploy", "write the deployment of a run config: one process per node, in lock-step");
  cmd->footer(
      "Example:\n"
      "  cooperrisk deploy deploy/experiments/default.yaml --output out/deploy/default\n"
      "  cooperrisk launch out/deploy/default/deployment.yaml\n"
      "  cooperrisk eval out/deploy/default/recording.db --output out/deploy/default\n"
      "metrics.json then equals the one of `cooperrisk run` on the same config.");
  cmd->add_option("config", o->config, "run config (YAML, deploy/experiments/)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->output, "directory of the deployment")->required();
  cmd->add_option("--vendors", o->vendors,
                  "fastdds, cyclone, or mixed (world, agents, fusion on Cyclone; risk, "
                  "planners, recorder on Fast DDS)")
      ->check(CLI::IsMember({"fastdds", "cyclone", "mixed"}));
  cmd->add_option("--domain", o->domain, "DDS domain (default 100 + pid % 100)")
      ->check(CLI::Range(0, 232));
  cmd->add_option("--timeout", o->timeout_s,
                  "every process gives up after this many wall seconds (default 120 + 5 x "
                  "duration_s)");
  cmd->add_flag("--netns", o->netns,
                "one network namespace per process, unicast peers, multicast off: DIR/netns.tsv "
                "for deploy/netns/rig.sh");
  cmd->add_option("--security", o->security,
                  "DDS Security with the PKI in this directory (deploy/security/make_pki.sh; "
                  "deploy names the identities it lacks)");
  auto* wall_time = cmd->add_flag("--wall-time", o->wall_time,
                "10 Hz on the system clock, no lock-step (the nodes use what has arrived); "
                "the launcher stops all duration_s + 10 s after every process is ready");
  cmd->add_option("--real-time-factor", o->real_time_factor,
                  "with --wall-time: sim seconds per wall second (default 1; below 1 for "
                  "machines or builds slower than the pipeline at 10 Hz, e.g. sanitizers)")
      ->check(CLI::Range(0.001, 1000.0))
      ->needs(wall_time);
  cmd->add_flag("--force", o->force, "replace an existing deployment in DIR");
  cmd->callback([o, &exit_code] { exit_code = run_deploy(*o); });
}

}  // namespace cooperrisk::tools
