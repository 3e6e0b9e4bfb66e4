#!/usr/bin/env python3
"""System test: the world and two agents as separate processes on DDS (loopback), mixed
vendors, in lock-step: cav1 (Fast DDS, PCL detector, 300 ms link) and rsu1 (Cyclone,
detector error model) process every tick; cav1's frames leave its link 3 ticks late.
A bad agent config fails with exit code 2 and names the file and the problem."""
import json
import pathlib
import subprocess
import sys
import tempfile

world, agent, deploy = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3])
scenario = deploy / "scenarios" / "crossroad_signal.yaml"
TICKS = 21
problems = []
with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    (tmp / "cav1.yaml").write_text(f"agent_id: cav1\nscenario: {scenario}\ndetector: pcl\n"
                                   "link: {latency_fixed_s: 0.3}\n")
    (tmp / "rsu1.yaml").write_text(f"agent_id: rsu1\nscenario: {scenario}\ndetector: model\n")
    procs = {}
    for name, bus in (("cav1", "fastdds"), ("rsu1", "cyclone")):
        procs[name] = subprocess.Popen([agent, "--config", str(tmp / f"{name}.yaml"), "--bus", bus, "--loopback",
                                        "--domain", "71", "--ticks", str(TICKS), "--timeout", "90"],
                                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    w = subprocess.run([world, "--scenario", str(scenario), "--bus", "cyclone", "--loopback", "--domain", "71",
                        "--duration", "2", "--lock-step", "cav1,rsu1", "--lock-step-timeout", "60"],
                       capture_output=True, text=True, timeout=180)
    results = {}
    for name, p in procs.items():
        out, err = p.communicate(timeout=120)
        if p.returncode != 0 or not out.strip():
            problems.append(f"{name}: exit {p.returncode}: {err}")
            continue
        results[name] = json.loads(out.strip().splitlines()[-1])
    if w.returncode != 0:
        problems.append(f"world: exit {w.returncode}: {w.stderr}")
    for name, r in results.items():
        if r["ticks"] != TICKS or r["rejected_inputs"] != 0 or r["detections"] == 0:
            problems.append(f"{name}: {r}")
    if "cav1" in results and results["cav1"]["frames_shared"] != TICKS - 3:
        problems.append(f"cav1 shared {results['cav1']['frames_shared']} frames, expected {TICKS - 3} "
                        "(300 ms = 3 ticks in the link)")
    if "rsu1" in results and results["rsu1"]["frames_shared"] != TICKS - 1:
        problems.append(f"rsu1 shared {results['rsu1']['frames_shared']} frames, expected {TICKS - 1} (100 ms)")
    print(f"world + 2 agents in lock-step: {results}")

    bad = tmp / "bad.yaml"
    bad.write_text(f"agent_id: cav9\nscenario: {scenario}\n")
    r = subprocess.run([agent, "--config", str(bad), "--bus", "cyclone", "--loopback", "--timeout", "1"],
                       capture_output=True, text=True, timeout=60)
    if r.returncode != 2 or "bad.yaml" not in r.stderr or "cav9" not in r.stderr:
        problems.append(f"unknown agent: exit {r.returncode}, stderr {r.stderr!r}")

if problems:
    print("\n".join(problems))
    sys.exit(1)
print("agents across processes and vendors: ok")
