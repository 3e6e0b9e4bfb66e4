#!/usr/bin/env python3
"""System test: the whole pipeline as separate processes on DDS (loopback), mixed vendors,
in lock-step and CLOSED LOOP: the world (Cyclone, CAVs follow v2x/plan), four agents
(alternating Fast DDS / Cyclone), the fusion server and the risk service (Fast DDS; see
check_risk.py for why), and one cooperrisk-planner per CAV (cav1 on Cyclone, cav2 on Fast
DDS) waiting for the risk node's report. Every tick each planner publishes a plan over
a fresh risk map (no fallback after tick 0, whose map can wait out slow discovery), and
the world drives the CAVs by them. Then: with the risk service absent, a planner falls
back to its stop plan on every tick; a bad planner config fails with exit 2 naming the
file and key."""
import json
import pathlib
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from lockstep_run import collect, run_world, start, start_agents  # noqa: E402

world, agent, fusion, risk, planner, deploy = (*sys.argv[1:6], pathlib.Path(sys.argv[6]).resolve())
scenario = deploy / "scenarios" / "crossroad_signal.yaml"
TICKS = 21
DOMAIN = "76"
AGENTS = {"cav1": "fastdds", "cav2": "cyclone", "rsu1": "fastdds", "rsu2": "cyclone"}
PLANNERS = {"cav1": "cyclone", "cav2": "fastdds"}
problems = []
with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    procs = start_agents(agent, scenario, AGENTS, DOMAIN, TICKS, tmp,
                         "{latency_fixed_s: 0.1, position_noise_m: 0.2}")
    procs["fusion"] = start([fusion, "--bus", "fastdds", "--loopback", "--domain", DOMAIN,
                             "--wait-for", ",".join(AGENTS), "--ticks", TICKS, "--timeout", "120"])
    (tmp / "risk.yaml").write_text(f"scenario: {scenario}\nwait_for: [fusion]\n"
                                   "risk_map: {encoding: uint16}\n")
    procs["risk"] = start([risk, "--config", tmp / "risk.yaml", "--bus", "fastdds", "--loopback",
                           "--domain", DOMAIN, "--ticks", TICKS, "--timeout", "120"])
    for ego, bus in PLANNERS.items():
        procs[f"planner_{ego}"] = start([planner, "--ego", ego, "--scenario", scenario, "--wait-for", "risk",
                                         "--bus", bus, "--loopback", "--domain", DOMAIN, "--ticks", TICKS,
                                         "--timeout", "120"])
    w = run_world(world, scenario, DOMAIN, 2, [*AGENTS, "fusion", "risk", *[f"planner_{e}" for e in PLANNERS]],
                  ["--closed-loop"])
    results = collect(procs, problems)
    if w.returncode != 0:
        problems.append(f"world: exit {w.returncode}: {w.stderr}")
    else:
        summary = json.loads(w.stdout.strip().splitlines()[-1])
        # Tick k > 0 moves each CAV by its plan of tick k - 1; the first tick(s) may brake
        # without one while the first plan is under way.
        if summary["plans_applied"] < 2 * (TICKS - 1) - 2:
            problems.append(f"world: plans_applied = {summary['plans_applied']}, expected about {2 * (TICKS - 1)}")
    for ego in PLANNERS:
        p = results.get(f"planner_{ego}")
        if p is None:
            continue
        if p["ticks"] != TICKS or p["plans"] != TICKS or p["ego_missing"] != 0 or p["inputs_rejected"] != 0:
            problems.append(f"planner {ego}: {p}, expected {TICKS} ticks and plans")
        if p["fallbacks"] > 1 or p["inputs"] < TICKS - 1:
            problems.append(f"planner {ego}: {p['fallbacks']} fallbacks with {p['inputs']} maps, expected "
                            "a fresh map at every tick (tick 0 may miss it)")
    print(f"world + 4 agents + fusion + risk + 2 planners, closed loop: {json.dumps(results.get('planner_cav1'))}")

    # The risk service is down: the planner plans its fallback stop on every tick.
    alone = start([planner, "--ego", "cav1", "--scenario", scenario, "--bus", "cyclone", "--loopback",
                   "--domain", DOMAIN, "--ticks", "5", "--timeout", "60"])
    w = run_world(world, scenario, DOMAIN, 0.4, ["planner_cav1"])
    r = collect({"alone": alone}, problems).get("alone")
    if r is not None and (r["plans"] != 5 or r["fallbacks"] != 5):
        problems.append(f"planner without a risk service: {r}, expected 5 fallback plans")

    bad = tmp / "bad_planner.yaml"
    bad.write_text("ego_id: cav1\nmpc: {dt_s: -0.1}\n")
    p = subprocess.run([planner, "--config", str(bad), "--bus", "cyclone", "--loopback", "--timeout", "1"],
                       capture_output=True, text=True, timeout=60)
    if p.returncode != 2 or "bad_planner.yaml" not in p.stderr or "mpc.dt_s" not in p.stderr:
        problems.append(f"bad planner config: exit {p.returncode}, stderr {p.stderr!r}")

if problems:
    print("\n".join(problems))
    sys.exit(1)
print("planners across processes and vendors, closed loop: ok")
