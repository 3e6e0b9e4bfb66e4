#!/usr/bin/env python3
"""System test of the README's main job: `cooperrisk demo --output DIR` exits 0 and
writes bus_check.json in which every message type crossed every bus pair intact."""
import json
import pathlib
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
print("demo: ok")
