#!/usr/bin/env python3
"""System test: runs `cooperrisk bench bus --json` (real processes, real DDS, every
vendor pair) and checks that every pair measured finite latencies without loss and
that ddsperf and the native Fast DDS ping/pong ran in the same invocation."""
import json
import math
import subprocess
import sys

exe = sys.argv[1]
cmd = [exe, "bench", "bus", "--json", "--round-trips", "300", "--round-trips-large", "20",
       "--ddsperf-seconds", "3"]
run = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
if run.returncode != 0:
    sys.exit(f"bench exited {run.returncode}: {run.stderr}")
data = json.loads(run.stdout)
problems = []
pairs = {(r["pair"], r["delivery"], r["payload_bytes"]) for r in data["bus"]}
expected = {(p, d, s) for p in ("fastdds->fastdds", "cyclone->cyclone", "fastdds->cyclone",
                                "cyclone->fastdds")
            for d in ("spin", "receive-thread") for s in (1024, 1048576)}
if pairs != expected:
    problems.append(f"measured {sorted(pairs)}, expected {sorted(expected)}")
for r in data["bus"]:
    name = f'{r["pair"]} {r["delivery"]} {r["payload_bytes"]} B'
    if r.get("p50_us") is None or not math.isfinite(r["p50_us"]) or r["p50_us"] <= 0:
        problems.append(f"{name}: no latency ({r.get('error')})")
    elif r["p99_us"] < r["p50_us"]:
        problems.append(f"{name}: p99 {r['p99_us']} < p50 {r['p50_us']}")
    if r.get("lost", 0) != 0:
        problems.append(f"{name}: {r['lost']} round trips lost")
ddsperf = [r for r in data.get("ddsperf", []) if r.get("p50_us")]
if len(ddsperf) != 4:
    problems.append(f"ddsperf rows with results: {len(ddsperf)}/4: {data.get('ddsperf')}")
native = data.get("fastdds_native", [])
native_rows = sorted((r["delivery"], r["payload_bytes"]) for r in native)
expected_native = [(m, s) for m in ("listener", "waitset") for s in (1024, 1048576)]
if native_rows != expected_native:
    problems.append(f"fastdds_native rows {native_rows}, expected {expected_native}")
for r in native:
    name = f'fastdds native {r["delivery"]} {r["payload_bytes"]} B'
    if f'ratio_to_ddsperf_{r["delivery"]}' not in r:
        problems.append(f"{name}: no ratio to ddsperf's {r['delivery']} mode")
    if r.get("p50_us") is None or not math.isfinite(r["p50_us"]) or r["p50_us"] <= 0:
        problems.append(f"{name}: no latency ({r.get('error')})")
    if r.get("lost") != 0:
        problems.append(f"{name}: lost {r.get('lost')} round trips")
for p in problems:
    print("FAIL:", p)
for r in data["bus"]:
    print(r["pair"], r["delivery"], r["payload_bytes"], "p50", r.get("p50_us"), "p99", r.get("p99_us"))
for r in native:
    print("fastdds native", r["delivery"], r["payload_bytes"], "p50", r.get("p50_us"), "p99", r.get("p99_us"))
sys.exit(1 if problems else 0)
