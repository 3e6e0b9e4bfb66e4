#!/usr/bin/env python3
"""System test: the process contract of every role executable (cooperrisk/cli/node_process.hpp,
docs/deployment.md). For cooperrisk-agent, -fusion, -risk, -planner, -world and -recorder:
  * a config with one bad field exits 2 naming the file and the field;
  * --check-config accepts the good config without touching the network;
  * with the good config on loopback DDS (alternating Fast DDS / Cyclone) the process writes
    its ready line within a deadline, and SIGTERM (SIGINT for one) ends it with exit 0 within
    a deadline, printing its summary; the recorder's recording is closed cleanly.
Then: a recorder and a world running together record ticks and the recording is closed
cleanly after SIGTERM; a world blocked in lock-step on an absent peer stops on SIGTERM
at once; a DDS profile with an unknown key exits 2 naming the file and key."""
import contextlib
import json
import pathlib
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from role_process import Role  # noqa: E402

agent, fusion, risk, planner, world, recorder = sys.argv[1:7]
deploy = pathlib.Path(sys.argv[7]).resolve()
scenario = deploy / "scenarios" / "crossroad_signal.yaml"
DOMAIN = "211"  # unit tests take 1-200 (pid based); the other system tests 61-83
READY_S = 30.0
STOP_S = 15.0
problems = []


def metadata(db):
    with contextlib.closing(sqlite3.connect(db)) as c:
        return dict(c.execute("SELECT key, value FROM run_metadata"))


with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    # name: (executable, bus, good config, bad config, the key the error must name)
    roles = {
        "agent": (agent, "fastdds", f"agent_id: cav1\nscenario: {scenario}\ndetector: model\n",
                  f"agent_id: cav1\nscenario: {scenario}\ndetector: model\nlink: {{latency_fixed_s: -1}}\n",
                  "link.latency_fixed_s"),
        "fusion": (fusion, "cyclone", "egos: [cav1, cav2]\n", "egos: [cav1]\nmode: sideways\n", "mode"),
        "risk": (risk, "fastdds", f"scenario: {scenario}\negos: [cav1]\n",
                 f"scenario: {scenario}\nrisk_map: {{encoding: bogus}}\n", "risk_map.encoding"),
        "planner": (planner, "cyclone", f"ego_id: cav1\nscenario: {scenario}\n",
                    f"ego_id: cav1\nscenario: {scenario}\nmpc: {{dt_s: -0.1}}\n", "mpc.dt_s"),
        "world": (world, "fastdds", f"scenario: {scenario}\nduration_s: 600\nreal_time_factor: 1.0\n",
                  f"scenario: {scenario}\nworld: {{rate_hz: 0}}\n", "world.rate_hz"),
        "recorder": (recorder, "cyclone", "output: alone.db\n", "output: x.db\ncommit_interval_ms: 0\n",
                     "commit_interval_ms"),
    }
    for name, (exe, bus, good, bad, key) in roles.items():
        good_file, bad_file = tmp / f"{name}_good.yaml", tmp / f"{name}_bad.yaml"
        good_file.write_text(good)
        bad_file.write_text(bad)

        p = subprocess.run([exe, "--config", bad_file, "--bus", bus, "--loopback", "--domain", DOMAIN],
                           capture_output=True, text=True, timeout=60)
        if p.returncode != 2 or bad_file.name not in p.stderr or key not in p.stderr:
            problems.append(f"{name}: bad config: exit {p.returncode}, expected 2 naming "
                            f"{bad_file.name} and {key}: {p.stderr!r}")

        p = subprocess.run([exe, "--config", good_file, "--check-config"], capture_output=True, text=True,
                           timeout=60)
        if p.returncode != 0 or "ok" not in p.stdout:
            problems.append(f"{name}: --check-config of a good config: exit {p.returncode}: {p.stderr!r}")

        sig = signal.SIGINT if name == "fusion" else signal.SIGTERM
        r = Role([exe, "--config", good_file, "--bus", bus, "--loopback", "--domain", DOMAIN])
        if not r.wait_ready(READY_S):
            r.stop(signal.SIGKILL)
            problems.append(f"{name}: no ready line within {READY_S} s: {r.stderr!r}")
            continue
        started = time.monotonic()
        code = r.stop(sig, STOP_S)
        stop_s = time.monotonic() - started
        if code != 0:
            problems.append(f"{name}: {signal.Signals(sig).name}: exit {code} (expected 0 within {STOP_S} s): "
                            f"{r.stderr!r}")
        elif not r.stdout.strip():
            problems.append(f"{name}: no summary on stdout after {signal.Signals(sig).name}")
        if name == "recorder":
            db = tmp / "alone.db"  # relative to the config file
            meta = metadata(db) if db.exists() else {}
            if meta.get("closed_cleanly") != "1" or meta.get("bus_kind") != "cyclone":
                problems.append(f"recorder: {db} run_metadata {meta}, expected closed_cleanly 1")
        print(f"{name}: bad config exit 2, --check-config ok, ready, {signal.Signals(sig).name} -> exit {code} "
              f"in {stop_s:.2f} s")

    # The recorder while a world publishes: ticks are recorded, SIGTERM closes the recording.
    (tmp / "rec.yaml").write_text("output: live.db\nscenario: crossroad_signal\n")
    rec = Role([recorder, "--config", tmp / "rec.yaml", "--bus", "fastdds", "--loopback", "--domain", DOMAIN,
                "--json"])
    w = Role([world, "--config", tmp / "world_good.yaml", "--bus", "cyclone", "--loopback", "--domain", DOMAIN])
    if not (rec.wait_ready(READY_S) and w.wait_ready(READY_S)):
        problems.append(f"recorder + world: not ready: {rec.stderr!r} {w.stderr!r}")
    else:
        db = tmp / "live.db"
        # Wait (deadline) until ticks are committed: the writer commits at every new tick. The
        # connection is closed each time: an open reader keeps the writer from leaving WAL mode.
        end, ticks = time.monotonic() + 30, 0
        while time.monotonic() < end and ticks < 5:
            try:
                with contextlib.closing(sqlite3.connect(f"file:{db}?mode=ro", uri=True)) as c:
                    ticks = c.execute("SELECT COUNT(DISTINCT tick) FROM clock").fetchone()[0]
            except sqlite3.Error:
                pass
            time.sleep(0.1)
        rc, wc = rec.stop(signal.SIGTERM, STOP_S), w.stop(signal.SIGTERM, STOP_S)
        meta = metadata(db)
        summary = json.loads(rec.stdout.strip().splitlines()[-1]) if rec.stdout.strip() else {}
        if rc != 0 or wc != 0 or meta.get("closed_cleanly") != "1" or summary.get("ticks", 0) < 5 \
                or summary.get("stopped_by") != "signal" or not summary.get("closed"):
            problems.append(f"recorder + world: exits {rc}/{wc}, metadata {meta}, summary {summary}, "
                            f"{ticks} ticks seen: {rec.stderr!r}")
        else:
            print(f"recorder + world: {summary['ticks']} ticks, {summary['messages']} messages, closed cleanly")

    # A world in lock-step with a peer that never reports stops on SIGTERM, not at the timeout.
    w = Role([world, "--config", tmp / "world_good.yaml", "--bus", "inproc", "--lock-step", "nobody",
              "--lock-step-timeout", "600"])
    if not w.wait_ready(READY_S):
        problems.append(f"world (inproc, lock-step): not ready: {w.stderr!r}")
    else:
        start = time.monotonic()
        code = w.stop(signal.SIGTERM, STOP_S)
        if code != 0:
            problems.append(f"world blocked in lock-step: SIGTERM -> exit {code}: {w.stderr!r}")
        else:
            print(f"world blocked in lock-step: SIGTERM -> exit 0 in {time.monotonic() - start:.2f} s")

    # A DDS profile is loaded by the strict config loader.
    (tmp / "bad_dds.yaml").write_text("domain_id: 3\nmulticast: false\npeer: [10.0.0.2]\n")
    p = subprocess.run([fusion, "--dds", tmp / "bad_dds.yaml", "--bus", "cyclone"], capture_output=True,
                       text=True, timeout=60)
    if p.returncode != 2 or "bad_dds.yaml" not in p.stderr or "'peer'" not in p.stderr:
        problems.append(f"bad DDS profile: exit {p.returncode}: {p.stderr!r}")

if problems:
    print("\n".join(problems))
    sys.exit(1)
print("role executables: bad configs, ready lines, clean shutdown on signals: ok")
