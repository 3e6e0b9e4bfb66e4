#!/usr/bin/env python3
"""System test: the pipeline up to the risk maps as separate processes on DDS (loopback),
mixed vendors, in lock-step: the world (Cyclone), four agents (two CAVs and two roadside
units, detector error model, alternating Fast DDS / Cyclone), the fusion server (Fast DDS)
waiting for every agent, and the risk service (Fast DDS; map predictor on the scenario's
lane graph, uint16 maps) waiting for the fusion server's views. The world lock-steps on
all six. Every tick is reported by the risk node with a prediction and a map for both
egos and no timeout. A bad risk config fails with exit code 2 naming the file and key.

The risk node runs on Fast DDS like the fusion server: the first sample of a new Fast DDS
writer to a Cyclone reader can be lost (docs/decisions/0003-dds-settings.md), and a lost
first view would cost one tick's lock-step timeout; the world <-> risk paths still cross
vendors."""
import json
import pathlib
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from lockstep_run import collect, run_world, start, start_agents  # noqa: E402

world, agent, fusion, risk, deploy = (*sys.argv[1:5], pathlib.Path(sys.argv[5]).resolve())
scenario = deploy / "scenarios" / "crossroad_signal.yaml"
TICKS = 21
DOMAIN = "75"
AGENTS = {"cav1": "fastdds", "cav2": "cyclone", "rsu1": "fastdds", "rsu2": "cyclone"}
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
    w = run_world(world, scenario, DOMAIN, 2, [*AGENTS, "fusion", "risk"])
    results = collect(procs, problems)
    if w.returncode != 0:
        problems.append(f"world: exit {w.returncode}: {w.stderr}")
    f = results.get("fusion")
    # Tick 0 may wait out a timeout when DDS discovery is slow (a loaded machine); every
    # later tick must flow through fusion and risk without waiting.
    if f is not None and (f["views"] < 2 * TICKS - 2 or f["wait_timeouts"] > 1):
        problems.append(f"fusion: {f}")
    r = results.get("risk")
    if r is not None:
        expected = {"ticks": TICKS, "predictions": r["views"], "maps": r["views"],
                    "objects_rejected": 0, "prediction_errors": 0, "predictions_rejected": 0,
                    "publish_failed": 0}
        for key, value in expected.items():
            if r[key] != value:
                problems.append(f"risk: {key} = {r[key]}, expected {value}")
        if r["wait_timeouts"] > 1 or not 2 * TICKS - 2 <= r["views"] <= 2 * TICKS:
            problems.append(f"risk: wait_timeouts = {r['wait_timeouts']}, views = {r['views']}, expected "
                            f"no timeout after tick 0 and {2 * TICKS} views (2 fewer at tick 0)")
        for ego in ("cav1", "cav2"):
            e = r["egos"].get(ego)
            if e is None or not TICKS - 1 <= e["maps"] == e["predictions"] <= TICKS:
                problems.append(f"risk: ego {ego}: {e}, expected {TICKS} predictions and maps "
                                "(one fewer at tick 0)")
        if r["objects_predicted"] == 0:
            problems.append("risk: no object was predicted")
    print(f"world + 4 agents + fusion + risk in lock-step: {json.dumps(results.get('risk'))}")

    bad = tmp / "bad_risk.yaml"
    bad.write_text("risk: {c3: -1}\n")
    p = subprocess.run([risk, "--config", str(bad), "--bus", "cyclone", "--loopback", "--timeout", "1"],
                       capture_output=True, text=True, timeout=60)
    if p.returncode != 2 or "bad_risk.yaml" not in p.stderr or "risk.c3" not in p.stderr:
        problems.append(f"bad risk config: exit {p.returncode}, stderr {p.stderr!r}")

if problems:
    print("\n".join(problems))
    sys.exit(1)
print("risk service across processes and vendors: ok")
