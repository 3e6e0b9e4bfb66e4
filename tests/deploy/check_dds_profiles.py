#!/usr/bin/env python3
"""Deployment test: the shipped DDS profiles carry real traffic between the vendors.
For the single-host profile (as shipped: it is loopback-only) and the unicast-peer profile
(its interface and peers adapted to 127.0.0.1, multicast stays off), in both directions:
a cooperrisk-world on one vendor and a cooperrisk-recorder on the other, both loading the
profile with --dds (the strict loader), exchange ticks: the recorder stops by itself after
5 ticks of v2x/clock (and at least 4 of v2x/ground_truth: the first sample of a new
writer/reader pair may be lost, docs/decisions/0003) and closes its recording cleanly.
Every profile is also accepted by --check-config of a role (what compose services run)."""
import contextlib
import json
import pathlib
import signal
import sqlite3
import subprocess
import sys
import tempfile

import yaml

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "system"))
from role_process import Role  # noqa: E402

world, recorder = sys.argv[1:3]
deploy = pathlib.Path(sys.argv[3]).resolve()
profiles = deploy / "dds"
scenario = deploy / "scenarios" / "crossroad_signal.yaml"
TICKS = 5
problems = []

with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    for path in sorted(profiles.glob("*.yaml")):
        p = subprocess.run([world, "--scenario", scenario, "--dds", path, "--check-config"],
                           capture_output=True, text=True, timeout=60)
        if p.returncode != 0:
            problems.append(f"{path.name}: --check-config: exit {p.returncode}: {p.stderr!r}")

    unicast = yaml.safe_load((profiles / "multi_host_unicast.yaml").read_text())
    assert unicast["multicast"] is False
    unicast.update(network_interface="127.0.0.1", peers=["127.0.0.1"])
    (tmp / "unicast_loopback.yaml").write_text(yaml.safe_dump(unicast))
    (tmp / "world.yaml").write_text(f"scenario: {scenario}\nduration_s: 600\nreal_time_factor: 5.0\n")

    cases = [("one_host", profiles / "one_host.yaml"), ("unicast", tmp / "unicast_loopback.yaml")]
    domain = 212  # the role test uses 211; unit tests 1-200
    for name, profile in cases:
        for world_bus, rec_bus in (("fastdds", "cyclone"), ("cyclone", "fastdds")):
            label = f"{name}: world {world_bus} -> recorder {rec_bus}"
            db = tmp / f"{name}_{world_bus}.db"
            (tmp / "rec.yaml").write_text(f"output: {db}\nticks: {TICKS}\nidle_s: 0.5\n")
            rec = Role([recorder, "--config", tmp / "rec.yaml", "--bus", rec_bus, "--dds", profile,
                        "--domain", domain, "--json", "--timeout", "60"])
            w = Role([world, "--config", tmp / "world.yaml", "--bus", world_bus, "--dds", profile,
                      "--domain", domain])
            domain += 1
            if not (rec.wait_ready(30) and w.wait_ready(30)):
                problems.append(f"{label}: not ready: {rec.stderr!r} {w.stderr!r}")
                rec.stop(signal.SIGKILL)
                w.stop(signal.SIGKILL)
                continue
            rc = rec.wait(60)  # stops by itself after TICKS ticks (or its 60 s timeout)
            wc = w.stop(signal.SIGTERM, 15)
            summary = json.loads(rec.stdout.strip().splitlines()[-1]) if rec.stdout.strip() else {}
            topics = summary.get("topics", {})
            meta = {}
            if db.exists():
                with contextlib.closing(sqlite3.connect(db)) as c:
                    meta = dict(c.execute("SELECT key, value FROM run_metadata"))
            if rc != 0 or wc != 0 or summary.get("stopped_by") != "ticks" \
                    or topics.get("v2x/clock", 0) < TICKS or topics.get("v2x/ground_truth", 0) < TICKS - 1 \
                    or meta.get("closed_cleanly") != "1":
                problems.append(f"{label}: exits {rc}/{wc}, summary {summary}, metadata {meta}: "
                                f"{rec.stderr!r} {w.stderr!r}")
            else:
                print(f"{label}: {topics['v2x/clock']} ticks, {summary['messages']} messages in "
                      f"{summary['seconds']:.2f} s")

if problems:
    print("\n".join(problems))
    sys.exit(1)
print("DDS profiles: strict load, Fast DDS <-> Cyclone on one_host and unicast peers: ok")
