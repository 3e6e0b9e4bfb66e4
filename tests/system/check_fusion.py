#!/usr/bin/env python3
"""System test: the perception pipeline as separate processes on DDS (loopback), mixed
vendors, in lock-step: the world (Cyclone), four agents (two CAVs and two roadside units,
detector error model, alternating Fast DDS / Cyclone) and the fusion server (Fast DDS)
waiting for every agent's frames. Every tick is fused for both egos, with no timeout and
no rejected frame. A bad fusion config fails with exit code 2 naming the key."""
import json
import pathlib
import subprocess
import sys
import tempfile

world, agent, fusion, deploy = sys.argv[1], sys.argv[2], sys.argv[3], pathlib.Path(sys.argv[4]).resolve()
scenario = deploy / "scenarios" / "crossroad_signal.yaml"
TICKS = 21
DOMAIN = "73"
AGENTS = {"cav1": "fastdds", "cav2": "cyclone", "rsu1": "fastdds", "rsu2": "cyclone"}
problems = []
with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    procs = {}
    for name, bus in AGENTS.items():
        (tmp / f"{name}.yaml").write_text(f"agent_id: {name}\nscenario: {scenario}\ndetector: model\n"
                                          "link: {latency_fixed_s: 0.2, position_noise_m: 0.2}\n")
        procs[name] = subprocess.Popen([agent, "--config", str(tmp / f"{name}.yaml"), "--bus", bus, "--loopback",
                                        "--domain", DOMAIN, "--ticks", str(TICKS), "--timeout", "120"],
                                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    procs["fusion"] = subprocess.Popen([fusion, "--bus", "fastdds", "--loopback", "--domain", DOMAIN,
                                        "--wait-for", ",".join(AGENTS), "--ticks", str(TICKS),
                                        "--timeout", "120"],
                                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    w = subprocess.run([world, "--scenario", str(scenario), "--bus", "cyclone", "--loopback", "--domain", DOMAIN,
                        "--duration", "2", "--lock-step", ",".join([*AGENTS, "fusion"]),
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
    if f is not None:
        expected = {"ticks": TICKS, "frames_rejected": 0, "wait_timeouts": 0, "views": 2 * TICKS,
                    "ego_frame_missing": 0}
        for key, value in expected.items():
            if f[key] != value:
                problems.append(f"fusion: {key} = {f[key]}, expected {value}")
        # Every agent's frames: own frames of the two CAVs every tick, shared frames from
        # tick 2 on (200 ms link). Frames published before the fusion server's readers
        # matched still arrive: the streams keep each agent's newest frame for late joiners.
        shared = sum(results[a]["frames_shared"] for a in AGENTS if a in results)
        if f["frames_received"] != 2 * TICKS + shared:
            problems.append(f"fusion received {f['frames_received']} frames, expected {2 * TICKS + shared}")
    print(f"world + 4 agents + fusion in lock-step: {results}")

    bad = tmp / "bad_fusion.yaml"
    bad.write_text("fusion: {nms_iou_threshold: 2}\n")
    r = subprocess.run([fusion, "--config", str(bad), "--bus", "cyclone", "--loopback", "--timeout", "1"],
                       capture_output=True, text=True, timeout=60)
    if r.returncode != 2 or "bad_fusion.yaml" not in r.stderr or "nms_iou_threshold" not in r.stderr:
        problems.append(f"bad fusion config: exit {r.returncode}, stderr {r.stderr!r}")

if problems:
    print("\n".join(problems))
    sys.exit(1)
print("fusion across processes and vendors: ok")
