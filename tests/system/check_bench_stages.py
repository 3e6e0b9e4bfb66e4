#!/usr/bin/env python3
"""System test: `cooperrisk bench --json --no-bus --repetitions 3` times every pipeline
stage on the fixed built-in scene. Every key of issue 10 is present; every stage whose
component is built is a finite positive median (with p90 >= median >= min); a null only
where the component is missing (predict_cooperrisk_ms without the shipped weights), with
the reason. Also: --only selects stages, an unknown stage is refused naming the stages,
and the table output names every stage it ran."""
import json
import math
import os
import subprocess
import sys

exe, models = sys.argv[1], sys.argv[2]
KEYS = ["lidar_scan_ms", "detect_pcl_ms", "fusion_ms", "predict_map_ms", "predict_cooperrisk_ms",
        "risk_map_ms", "risk_map_naive_ms", "plan_warm_ms", "plan_cold_ms"]
# The components that may be absent from a build, and what makes them present.
optional = {"predict_cooperrisk_ms": os.path.isfile(os.path.join(models, "cooperrisk.safetensors"))}
problems = []


def run(args, timeout=300):
    return subprocess.run([exe, "bench", *args], capture_output=True, text=True, timeout=timeout)


r = run(["--json", "--no-bus", "--repetitions", "3"])
if r.returncode != 0:
    sys.exit(f"bench exited {r.returncode}: {r.stderr}")
data = json.loads(r.stdout)
if "bus" in data:
    problems.append("--no-bus: the output has a bus object")
if data.get("repetitions") != 3:
    problems.append(f"repetitions = {data.get('repetitions')}, expected 3")
for key in KEYS:
    if key not in data:
        problems.append(f"{key}: missing")
        continue
    value = data[key]
    stage = data["stages"][key[:-3]]
    built = optional.get(key, True)
    if value is None:
        if built:
            problems.append(f"{key}: null although its component is built "
                            f"({stage.get('unavailable')})")
        elif not stage.get("unavailable"):
            problems.append(f"{key}: null without a reason")
        continue
    if not built:
        problems.append(f"{key}: {value} although its component is not built")
    if not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        problems.append(f"{key}: {value!r}, expected a finite positive number")
        continue
    if stage["median_ms"] != value or stage["runs"] != 3:
        problems.append(f"{key}: stages entry {stage} does not match")
    if not stage["min_ms"] <= stage["median_ms"] <= stage["p90_ms"]:
        problems.append(f"{key}: min {stage['min_ms']} <= median <= p90 {stage['p90_ms']} fails")
    if not stage.get("workload"):
        problems.append(f"{key}: no workload description")
# The baselines are slower than what they are the baseline of (same scene, same run).
if data.get("risk_map_ms") and data.get("risk_map_naive_ms"):
    if data["risk_map_naive_ms"] <= data["risk_map_ms"]:
        problems.append(f"naive risk map {data['risk_map_naive_ms']} ms <= fast "
                        f"{data['risk_map_ms']} ms")
if data.get("plan_warm_ms") and data.get("plan_cold_ms"):
    if data["plan_cold_ms"] <= data["plan_warm_ms"]:
        problems.append(f"cold plan {data['plan_cold_ms']} ms <= warm {data['plan_warm_ms']} ms")
scene = data.get("scene", {})
if scene.get("participants", 0) <= 0 or scene.get("tracks_in_range", 0) <= 0:
    problems.append(f"scene without participants or tracks: {scene}")

# --only: just those stages, in the table output.
r = run(["--no-bus", "--only", "predict_map,risk_map", "--repetitions", "1"])
if r.returncode != 0:
    problems.append(f"--only predict_map,risk_map exited {r.returncode}: {r.stderr}")
else:
    rows = [line.split()[0] for line in r.stdout.splitlines()[2:] if line.strip()]
    if rows != ["predict_map", "risk_map"]:
        problems.append(f"--only predict_map,risk_map printed rows {rows}")
r = run(["--json", "--no-bus", "--only", "predict_map", "--repetitions", "1"])
if r.returncode != 0 or set(k for k in json.loads(r.stdout) if k.endswith("_ms")) != {"predict_map_ms"}:
    problems.append(f"--json --only predict_map: {r.returncode} {r.stdout[:300]} {r.stderr}")
# An unknown stage: refused before any work, naming the stages.
r = run(["--no-bus", "--only", "lidar_scan,warp_drive"], timeout=30)
if r.returncode == 0 or "warp_drive" not in r.stderr or "plan_cold" not in r.stderr:
    problems.append(f"--only warp_drive: exit {r.returncode}, stderr {r.stderr!r}")

for p in problems:
    print("FAIL:", p)
for key in KEYS:
    print(key, data.get(key))
sys.exit(1 if problems else 0)
