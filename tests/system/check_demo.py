#!/usr/bin/env python3
"""System test of the README's main job: `cooperrisk demo --output DIR` exits 0 and
writes bus_check.json in which every message type crossed every bus pair intact, the
stages' JSON files, and the outputs: metrics.json with every key of every run finite
(V2X AP above single-agent AP), report.md referencing valid PNG figures."""
import json
import math
import pathlib
import re
import struct
import subprocess
import sys
import tempfile

exe = sys.argv[1]
with tempfile.TemporaryDirectory() as out:
    run = subprocess.run([exe, "demo", "--output", out], capture_output=True, text=True, timeout=300)
    print(run.stdout)
    if run.returncode != 0:
        sys.exit(f"demo exited {run.returncode}: {run.stderr}")
    report = json.loads((pathlib.Path(out) / "bus_check.json").read_text())
    rows = report["crossings"]
    pairs = {r["pair"] for r in rows}
    types = {r["type"] for r in rows}
    bad = [r for r in rows if r["error"] or r["received_equal"] != r["sent"] or r["sent"] == 0]
    if len(pairs) != 5 or len(types) != 9 or bad or not report["ok"]:
        sys.exit(f"pairs {sorted(pairs)}, types {sorted(types)}, failed rows {bad}")
    # The world stage: 10 s of the default scenario at 10 Hz, every ground truth
    # delivered, a populated scene, a picture.
    world = json.loads((pathlib.Path(out) / "world.json").read_text())
    if not world.get("ok") or world.get("ticks") != 101 or world.get("ground_truth_received") != 101:
        sys.exit(f"world stage: {world}")
    if world.get("most_participants", 0) < 10 or world.get("agents") != 4:
        sys.exit(f"world stage scene too small: {world}")
    svg = pathlib.Path(world["picture"]).read_text()
    if not svg.startswith("<svg") or svg.count("<rect") < 10 or "cav1" not in svg:
        sys.exit("world.svg is not a picture of the scene")
    # The perception-to-risk stage: four agents, fusion (v2x and single) and the risk
    # service in lock-step on the default scenario; V2X must beat the ego alone and every
    # tick must give each ego a prediction and a risk map.
    perception = json.loads((pathlib.Path(out) / "perception.json").read_text())
    if not perception.get("ok") or perception.get("ticks") != 100:
        sys.exit(f"perception stage: {perception}")
    if not perception["ap_v2x"] > perception["ap_single"] > 0.0:
        sys.exit(f"perception stage: AP v2x {perception['ap_v2x']} not above single {perception['ap_single']}")
    if perception["risk_maps"] != 200 or perception["predictions"] != 200 or not perception["peak_risk"] > 0:
        sys.exit(f"perception stage: predictions/maps missing: {perception}")
    svg = pathlib.Path(perception["picture"]).read_text()
    if not svg.startswith("<svg") or "fused track" not in svg:
        sys.exit("perception.svg does not show the fused tracks")
    # The planning stage: both planner variants plan every tick for both CAVs; the
    # risk-aware MPC collides less often than the same MPC without the risk term.
    planning = json.loads((pathlib.Path(out) / "planning.json").read_text())
    if not planning.get("ok") or planning.get("ticks") != 200 or planning["plans_risk_aware"] != 400:
        sys.exit(f"planning stage: {planning}")
    if not planning["cr_risk_aware"] < planning["cr_risk_blind"]:
        sys.exit(f"planning stage: risk-aware CR {planning['cr_risk_aware']} not below "
                 f"risk-blind {planning['cr_risk_blind']}")
    # The outputs: metrics.json with the keys, finite, one run per perception mode.
    metrics = json.loads((pathlib.Path(out) / "metrics.json").read_text())
    keys = ["scenario", "perception", "predictor", "frames", "ap50", "min_ade", "min_fde",
            "epa", "tor", "cr", "cr_risk_blind"]
    runs = {r.get("perception"): r for r in metrics.get("runs", [])}
    if set(runs) != {"v2x", "single"} or not isinstance(metrics.get("config"), dict):
        sys.exit(f"metrics.json: runs {sorted(map(str, runs))}, config {metrics.get('config')}")
    for mode, r in runs.items():
        missing = [k for k in keys if k not in r]
        if missing:
            sys.exit(f"metrics.json run {mode}: missing {missing}")
        bad = [k for k in keys[3:] if not isinstance(r[k], (int, float)) or not math.isfinite(r[k])]
        if bad or r["frames"] <= 0 or not all(isinstance(r[k], str) and r[k] for k in keys[:3]):
            sys.exit(f"metrics.json run {mode}: not finite or empty: {bad}: {r}")
        if not 0 <= r["ap50"] <= 1 or not 0 <= r["epa"] <= 1 or not 0 <= r["tor"] <= 1:
            sys.exit(f"metrics.json run {mode}: out of range: {r}")
    if not runs["v2x"]["ap50"] > runs["single"]["ap50"]:
        sys.exit(f"metrics.json: AP v2x {runs['v2x']['ap50']} not above single {runs['single']['ap50']}")
    if runs["v2x"].get("closed_loop_collisions") is None:
        sys.exit("metrics.json: the v2x run has no closed-loop collisions")
    if "AP@0.5" not in run.stdout or "minADE" not in run.stdout:
        sys.exit("the demo printed no summary table")
    # report.md: the table and the figures, each a valid PNG.
    report_md = (pathlib.Path(out) / "report.md").read_text()
    if "| v2x |" not in report_md or "| single |" not in report_md or "global" not in report_md:
        sys.exit("report.md has no table of both runs or no AP convention")
    pngs = re.findall(r"!\[[^\]]*\]\(([^)]+\.png)\)", report_md)
    if len(pngs) < 2:
        sys.exit(f"report.md embeds {len(pngs)} PNG figures")
    for name in pngs:
        data = (pathlib.Path(out) / name).read_bytes()
        if not data.startswith(b"\x89PNG\r\n\x1a\n") or len(data) < 1000 or data[12:16] != b"IHDR":
            sys.exit(f"{name} is not a PNG")
        width, height = struct.unpack(">II", data[16:24])
        if width < 600 or height < 200:
            sys.exit(f"{name}: {width} x {height} is too small to read")
print("demo: ok")
