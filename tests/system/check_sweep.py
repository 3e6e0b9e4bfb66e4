#!/usr/bin/env python3
"""System test: `cooperrisk sweep` runs a small Table-1 grid and two Figure-4 curves as
parallel `cooperrisk run` processes, writes table1.md/.csv, figure4.csv/.png and
sweep.json, and a run that fails (a 100 s delay, beyond the link's 60 s limit) is
reported with its reason while every other run completes (exit 1, not a crash)."""
import csv
import json
import pathlib
import struct
import subprocess
import sys
import tempfile

cli, deploy = sys.argv[1], pathlib.Path(sys.argv[2]).resolve()
problems = []

with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    (tmp / "base.yaml").write_text("duration_s: 6\npredictor: map\n")
    (tmp / "sweep.yaml").write_text(
        "base: base.yaml\n"
        "jobs: 2\n"
        "table1: {perception: [v2x, single], predictors: [map]}\n"
        "figure4: {predictors: [cv, map], position_noise_m: [0.0, 1.0], heading_noise_deg: [],\n"
        "          delay_s: [0.0, 100.0]}\n")
    dry = subprocess.run([cli, "sweep", tmp / "sweep.yaml", "--dry-run"], capture_output=True,
                         text=True, timeout=60)
    # 2 Table-1 runs; per predictor: the clean run (shared by both curves), noise 1.0, delay 100.
    if dry.returncode != 0 or "8 runs" not in dry.stdout:
        problems.append(f"dry run: exit {dry.returncode}: {dry.stdout} {dry.stderr}")
    out = tmp / "out"
    r = subprocess.run([cli, "sweep", tmp / "sweep.yaml", "--output", out], capture_output=True,
                       text=True, timeout=600)
    if r.returncode != 1:
        problems.append(f"sweep with 2 failing runs: exit {r.returncode} (expected 1): {r.stderr}")
    summary = json.loads((out / "sweep.json").read_text())
    failed = {x["id"]: x["error"] for x in summary["runs"] if x["error"]}
    if set(failed) != {"figure4_delay_s_100_cv", "figure4_delay_s_100_map"} or summary["failed"] != 2:
        problems.append(f"failed runs: {failed}")
    for run_id, error in failed.items():
        if "latency_fixed_s" not in error:
            problems.append(f"{run_id}: the reason does not name the field: {error}")
        if not (out / "runs" / run_id / "log.txt").is_file():
            problems.append(f"{run_id}: no log.txt")
    table = list(csv.DictReader((out / "table1.csv").open()))
    if [(t["perception"], t["predictor"], t["status"]) for t in table] != [("v2x", "map", "ok"),
                                                                            ("single", "map", "ok")]:
        problems.append(f"table1.csv rows: {table}")
    elif not float(table[0]["ap50"]) > float(table[1]["ap50"]) > 0:
        problems.append(f"table1: V2X AP {table[0]['ap50']} not above single {table[1]['ap50']}")
    if "| v2x | map |" not in (out / "table1.md").read_text():
        problems.append("table1.md has no v2x/map row")
    lines = list(csv.DictReader((out / "figure4.csv").open()))
    points = {(p["axis"], p["level"], p["predictor"]): p for p in lines}
    expected = {(a, l, p) for p in ("cv", "map") for a, l in
                (("position_noise_m", "0"), ("position_noise_m", "1"), ("delay_s", "0"), ("delay_s", "100"))}
    if set(points) != expected:
        problems.append(f"figure4.csv points {sorted(points)}")
    else:
        for p in ("cv", "map"):
            clean, noisy = points[("position_noise_m", "0", p)], points[("position_noise_m", "1", p)]
            if clean["epa"] != points[("delay_s", "0", p)]["epa"]:
                problems.append(f"{p}: the shared clean run differs between curves")
            if not float(noisy["epa"]) < float(clean["epa"]):
                problems.append(f"{p}: EPA with 1 m noise {noisy['epa']} not below clean {clean['epa']}")
            if points[("delay_s", "100", p)]["epa"] != "" or points[("delay_s", "100", p)]["status"] == "ok":
                problems.append(f"{p}: the failed run has a value: {points[('delay_s', '100', p)]}")
    png = (out / "figure4.png").read_bytes()
    if png[:8] != b"\x89PNG\r\n\x1a\n":
        problems.append("figure4.png is not a PNG")
    else:
        width, height = struct.unpack(">II", png[16:24])
        if width != 2 * 560 or height != 420:  # two panels: heading noise had no levels
            problems.append(f"figure4.png is {width} x {height}")

for p in problems:
    print("FAIL:", p)
print(r.stdout)
sys.exit(1 if problems else 0)
