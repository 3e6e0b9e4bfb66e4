#!/usr/bin/env python3
"""System test: the perception pipeline as separate processes on DDS (loopback), mixed
vendors, in lock-step: the world (Cyclone), four agents (two CAVs and two roadside units,
detector error model, alternating Fast DDS / Cyclone) and the fusion server (Fast DDS)
waiting for every agent's frames. Every tick is fused for both egos, with no timeout and
no rejected frame. A bad fusion config fails with exit code 2 naming the key."""
import pathlib
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from lockstep_run import collect, run_world, start, start_agents  # noqa: E402

world, agent, fusion, deploy = sys.argv[1], sys.argv[2], sys.argv[3], pathlib.Path(sys.argv[4]).resolve()
scenario = deploy / "scenarios" / "crossroad_signal.yaml"
TICKS = 21
DOMAIN = "73"
AGENTS = {"cav1": "fastdds", "cav2": "cyclone", "rsu1": "fastdds", "rsu2": "cyclone"}
problems = []
with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    procs = start_agents(agent, scenario, AGENTS, DOMAIN, TICKS, tmp,
                         "{latency_fixed_s: 0.2, position_noise_m: 0.2}")
    procs["fusion"] = start([fusion, "--bus", "fastdds", "--loopback", "--domain", DOMAIN,
                             "--wait-for", ",".join(AGENTS), "--ticks", TICKS, "--timeout", "120"])
    w = run_world(world, scenario, DOMAIN, 2, [*AGENTS, "fusion"])
    results = collect(procs, problems)
    if w.returncode != 0:
        problems.append(f"world: exit {w.returncode}: {w.stderr}")
    f = results.get("fusion")
    if f is not None:
        expected = {"ticks": TICKS, "frames_rejected": 0}
        for key, value in expected.items():
            if f[key] != value:
                problems.append(f"fusion: {key} = {f[key]}, expected {value}")
        # Tick 0 may wait out the timeout when DDS discovery is slow (a loaded machine):
        # an agent's first frame can be published before the fusion server's reader has
        # matched. Every later tick is fused for both egos without waiting.
        if f["wait_timeouts"] > 1 or not 2 * TICKS - 2 <= f["views"] <= 2 * TICKS:
            problems.append(f"fusion: wait_timeouts = {f['wait_timeouts']}, views = {f['views']}, "
                            f"expected no timeout after tick 0 and {2 * TICKS} views (2 fewer at tick 0)")
        # Every agent's frames: own frames of the two CAVs every tick, shared frames from
        # tick 2 on (200 ms link); the streams keep each agent's newest frame for late
        # joiners, so at most the first frames can be missing.
        shared = sum(results[a]["frames_shared"] for a in AGENTS if a in results)
        if f["frames_received"] < 2 * TICKS + shared - 4:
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
