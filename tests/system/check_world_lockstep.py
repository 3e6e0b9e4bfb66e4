#!/usr/bin/env python3
"""System test: cooperrisk-world and `cooperrisk watch` as separate processes on DDS
(loopback), one vendor each way, in lock-step: the watcher sees every tick once and in
order, the world finishes only after every tick was reported. A bad scenario file
fails with exit code 2 and a message naming the file and the key."""
import json
import pathlib
import subprocess
import sys
import tempfile

world, cli, scenarios = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3])
problems = []
TICKS = 21  # 2 s of sim time at 10 Hz

for domain, (world_bus, watch_bus) in enumerate([("cyclone", "fastdds"), ("fastdds", "cyclone")], start=61):
    watch = subprocess.Popen([cli, "watch", "--bus", watch_bus, "--loopback", "--domain", str(domain),
                              "--ticks", str(TICKS), "--report-as", "watcher", "--json", "--timeout", "60"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    w = subprocess.run([world, "--scenario", str(scenarios / "t_junction.yaml"), "--bus", world_bus,
                        "--loopback", "--domain", str(domain), "--duration", "2", "--lock-step", "watcher",
                        "--lock-step-timeout", "30"], capture_output=True, text=True, timeout=120)
    out, err = watch.communicate(timeout=120)
    pair = f"world {world_bus} -> watch {watch_bus}"
    if w.returncode != 0:
        problems.append(f"{pair}: world exit {w.returncode}: {w.stderr}")
        continue
    result = json.loads(w.stdout.strip().splitlines()[-1])
    seen = json.loads(out.strip().splitlines()[-1]) if out.strip() else {}
    if result.get("ticks") != TICKS or not result.get("ok"):
        problems.append(f"{pair}: world published {result}")
    expect = {"complete": True, "first_tick": 0, "last_tick": TICKS - 1, "out_of_order": 0,
              "ticks_received": TICKS, "ground_truth_received": TICKS}
    for key, value in expect.items():
        if seen.get(key) != value:
            problems.append(f"{pair}: watcher {key} = {seen.get(key)}, expected {value} ({seen}, {err})")
    if seen.get("objects_last", 0) < 5:
        problems.append(f"{pair}: only {seen.get('objects_last')} objects in the last ground truth")
    print(f"{pair}: {TICKS} ticks in lock-step, wall {result['wall_time_s']:.2f} s, "
          f"re-sent {result.get('republished')}, last frame {seen.get('objects_last')} objects")

with tempfile.TemporaryDirectory() as tmp:
    bad = pathlib.Path(tmp) / "bad.yaml"
    bad.write_text("name: bad\nlayout: {kind: pentagon}\n")
    r = subprocess.run([world, "--scenario", str(bad), "--bus", "inproc"], capture_output=True, text=True, timeout=60)
    if r.returncode != 2 or "bad.yaml" not in r.stderr or "layout.kind" not in r.stderr:
        problems.append(f"bad layout kind: exit {r.returncode}, stderr {r.stderr!r}")

if problems:
    print("\n".join(problems))
    sys.exit(1)
print("world lock-step across processes and vendors: ok")
