#!/usr/bin/env python3
"""System test: `cooperrisk record` (Cyclone) records a cooperrisk-world run (Fast DDS)
in lock-step, so every tick is in the database; the recording answers plain SQL; `cooperrisk
replay` (Cyclone) republishes it into a second recorder (Fast DDS) and the two recordings
hold the same ground truth and clock rows. A file that is not a recording fails with
exit 2 naming it. No fixed sleeps: the world waits for the recorder's report each tick,
replay waits until every topic has a subscriber."""
import json
import pathlib
import sqlite3
import subprocess
import sys
import tempfile

world, cli, scenarios = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3])
problems = []
TICKS = 21  # 2 s of sim time at 10 Hz


def summary(proc, name):
    out, err = proc.communicate(timeout=120)
    if proc.returncode != 0:
        problems.append(f"{name}: exit {proc.returncode}: {err}")
        return {}
    return json.loads(out.strip().splitlines()[-1])


def rows(path, sql):
    with sqlite3.connect(path) as db:
        return db.execute(sql).fetchall()


with tempfile.TemporaryDirectory() as tmp:
    first, second = pathlib.Path(tmp) / "run.db", pathlib.Path(tmp) / "replayed.db"
    rec = subprocess.Popen([cli, "record", "--bus", "cyclone", "--loopback", "--domain", "81", "-o", first,
                            "--ticks", str(TICKS), "--idle", "1", "--duration", "120", "--report-as",
                            "recorder", "--scenario", "t_junction", "--json", "-q"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    w = subprocess.run([world, "--scenario", str(scenarios / "t_junction.yaml"), "--bus", "fastdds",
                        "--loopback", "--domain", "81", "--duration", "2", "--lock-step", "recorder",
                        "--lock-step-timeout", "60"], capture_output=True, text=True, timeout=180)
    if w.returncode != 0:
        problems.append(f"world: exit {w.returncode}: {w.stderr}")
    recorded = summary(rec, "record")
    if recorded.get("ticks") != TICKS or recorded.get("topics", {}).get("v2x/ground_truth") != TICKS:
        problems.append(f"record: {recorded}")
    if first.exists():
        meta = dict(rows(first, "SELECT key, value FROM run_metadata"))
        for key, value in {"schema_version": "1", "bus_kind": "cyclone", "scenario": "t_junction",
                           "closed_cleanly": "1"}.items():
            if meta.get(key) != value:
                problems.append(f"run_metadata.{key} = {meta.get(key)!r}, expected {value!r}")
        ticks = rows(first, "SELECT count(DISTINCT tick), min(tick), max(tick) FROM clock")[0]
        if ticks != (TICKS, 0, TICKS - 1):
            problems.append(f"clock ticks (count, min, max) = {ticks}")
        objects = rows(first, "SELECT count(*) FROM ground_truth_object o JOIN ground_truth g "
                              "ON o.parent_id = g.id WHERE g.frame = 20 AND o.box_length_m > 0")[0][0]
        if objects < 5:
            problems.append(f"only {objects} ground-truth objects in frame 20")
        print(f"recorded {recorded.get('messages')} messages, {TICKS} ticks, {objects} objects in the last frame")

        rec2 = subprocess.Popen([cli, "record", "--bus", "fastdds", "--loopback", "--domain", "82", "-o", second,
                                 "--ticks", str(TICKS), "--idle", "1", "--duration", "120", "--json", "-q"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        rep = subprocess.run([cli, "replay", first, "--bus", "cyclone", "--loopback", "--domain", "82",
                              "--speed", "4", "--wait-match", "60", "--json", "-q"],
                             capture_output=True, text=True, timeout=180)
        if rep.returncode != 0:
            problems.append(f"replay: exit {rep.returncode}: {rep.stderr}")
        replayed = json.loads(rep.stdout.strip().splitlines()[-1]) if rep.stdout.strip() else {}
        if replayed.get("messages") != recorded.get("messages"):
            problems.append(f"replay published {replayed}, recorded {recorded}")
        again = summary(rec2, "second record")
        if again.get("topics", {}).get("v2x/ground_truth") != TICKS:
            problems.append(f"second record: {again}")
        truth = ("SELECT g.frame, o.idx, o.object_id, o.agent_id, o.object_class, o.box_x_m, o.box_y_m, "
                 "o.box_yaw_rad, o.vx_mps, o.vy_mps FROM ground_truth g JOIN ground_truth_object o "
                 "ON o.parent_id = g.id ORDER BY g.frame, o.idx")
        clocks = "SELECT DISTINCT tick, sim_time_ns FROM clock ORDER BY tick"
        if second.exists() and (rows(first, truth) != rows(second, truth) or rows(first, clocks) != rows(second, clocks)):
            problems.append("the replayed recording differs from the original in ground truth or clock")
        span = rows(first, "SELECT (max(receive_time_ns) - min(receive_time_ns)) * 1e-9 FROM messages")[0][0]
        print(f"replayed {replayed.get('messages')} messages in {replayed.get('seconds', 0):.2f} s "
              f"(recorded span {span:.2f} s at speed 4)")

    notes = pathlib.Path(tmp) / "notes.csv"
    notes.write_text("t,x\n0,1\n")
    bad = subprocess.run([cli, "replay", notes, "--bus", "cyclone", "--loopback", "--domain", "83"],
                         capture_output=True, text=True, timeout=60)
    if bad.returncode != 2 or f"{notes}: not a SQLite database" not in bad.stderr:
        problems.append(f"replay of a CSV: exit {bad.returncode}, stderr {bad.stderr!r}")

if problems:
    print("\n".join(problems))
    sys.exit(1)
print("record, query and replay across processes and vendors: ok")
