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

world, agent, fusion, risk, deploy = (*sys.argv[1:5], pathlib.Path(sys.argv[5]).resolve())
scenario = deploy / "scenarios" / "crossroad_signal.yaml"
TICKS = 21
DOMAIN = "75"
AGENTS = {"cav1": "fastdds", "cav2": "cyclone", "rsu1": "fastdds", "rsu2": "cyclone"}
problems = []
with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    procs = {}
    for name, bus in AGENTS.items():
        (tmp / f"{name}.yaml").write_text(f"agent_id: {name}\nscenario: {scenario}\ndetector: model\n"
                                          "link: {latency_fixed_s: 0.1, position_noise_m: 0.2}\n")
        procs[name] = subprocess.Popen([agent, "--config", str(tmp / f"{name}.yaml"), "--bus", bus, "--loopback",
                                        "--domain", DOMAIN, "--ticks", str(TICKS), "--timeout", "120"],
                                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    procs["fusion"] = subprocess.Popen([fusion, "--bus", "fastdds", "--loopback", "--domain", DOMAIN,
                                        "--wait-for", ",".join(AGENTS), "--ticks", str(TICKS),
                                        "--timeout", "120"],
                                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    (tmp / "risk.yaml").write_text(f"scenario: {scenario}\nwait_for: [fusion]\n"
                                   "risk_map: {encoding: uint16}\n")
    procs["risk"] = subprocess.Popen([risk, "--config", str(tmp / "risk.yaml"), "--bus", "fastdds",
                                      "--loopback", "--domain", DOMAIN, "--ticks", str(TICKS),
                                      "--timeout", "120"],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    w = subprocess.run([world, "--scenario", str(scenario), "--bus", "cyclone", "--loopback", "--domain", DOMAIN,
                        "--duration", "2", "--lock-step", ",".join([*AGENTS, "fusion", "risk"]),
                        "--lock-step-timeout", "60"],
                       capture_output=True, text=True, timeout=180)
    results = {}
    for name, p in procs.items():
        out, err = p.communicate(timeout=150)
        if p.returncode != 0 or not out.strip():
            problems.append(f"{name}: exit {p.returncode}: {err}")
            continue
        results[name] = json.loads(out.strip().splitlines()[-1])
    if w.returncode != 0:
        problems.append(f"world: exit {w.returncode}: {w.stderr}")
    f = results.get("fusion")
    if f is not None and (f["views"] != 2 * TICKS or f["wait_timeouts"] != 0):
        problems.append(f"fusion: {f}")
    r = results.get("risk")
    if r is not None:
        expected = {"ticks": TICKS, "views": 2 * TICKS, "predictions": 2 * TICKS, "maps": 2 * TICKS,
                    "wait_timeouts": 0, "objects_rejected": 0, "prediction_errors": 0,
                    "predictions_rejected": 0, "publish_failed": 0}
        for key, value in expected.items():
            if r[key] != value:
                problems.append(f"risk: {key} = {r[key]}, expected {value}")
        for ego in ("cav1", "cav2"):
            e = r["egos"].get(ego)
            if e is None or e["maps"] != TICKS or e["predictions"] != TICKS:
                problems.append(f"risk: ego {ego}: {e}, expected {TICKS} predictions and maps")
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
