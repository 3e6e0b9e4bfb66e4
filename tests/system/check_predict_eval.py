#!/usr/bin/env python3
"""System test: `cooperrisk predict-eval --predictor cv --json` on a short generated
scenario and on the NGSIM CommonRoad sample prints one JSON object with the metric keys
and sane values; a bad file fails with exit code 2 and a message naming it.

Usage: check_predict_eval.py COOPERRISK_EXE DEPLOY_DIR
"""
import json
import pathlib
import subprocess
import sys
import tempfile

exe, deploy = sys.argv[1], pathlib.Path(sys.argv[2])
problems = []
KEYS = ("predictor", "samples", "min_ade", "min_fde", "min_ade_k1", "min_fde_k1",
        "miss_rate", "tor", "epa", "wall_s")


def run(*args):
    return subprocess.run([exe, "predict-eval", *args], capture_output=True, text=True,
                          timeout=120)


def check_report(name, result):
    if result.returncode != 0:
        problems.append(f"{name}: exit {result.returncode}: {result.stderr}")
        return None
    try:
        report = json.loads(result.stdout)
    except json.JSONDecodeError as e:
        problems.append(f"{name}: not JSON ({e}): {result.stdout[:200]!r}")
        return None
    missing = [k for k in KEYS if k not in report]
    if missing:
        problems.append(f"{name}: keys missing: {missing}")
        return None
    if report["predictor"] not in ("cv", "map"):
        problems.append(f"{name}: predictor {report['predictor']!r}")
    if report["samples"] <= 0:
        problems.append(f"{name}: no samples")
    for key in ("min_ade", "min_fde", "min_ade_k1", "min_fde_k1"):
        v = report[key]
        if not isinstance(v, (int, float)) or not 0.0 <= v < 30.0:
            problems.append(f"{name}: {key} = {v!r}, expected a number in [0, 30) m")
    if isinstance(report["min_ade"], float) and isinstance(report["min_ade_k1"], float):
        if report["min_ade"] > report["min_ade_k1"] + 1e-9:
            problems.append(f"{name}: minADE(K=6) {report['min_ade']} > minADE(K=1)")
        if report["min_fde"] > report["min_fde_k1"] + 1e-9:
            problems.append(f"{name}: minFDE(K=6) {report['min_fde']} > minFDE(K=1)")
    for key in ("miss_rate", "tor", "epa"):
        v = report[key]
        if not isinstance(v, (int, float)) or not 0.0 <= v <= 1.0:
            problems.append(f"{name}: {key} = {v!r}, expected a number in [0, 1]")
    if report["matched_agents"] <= 0:
        problems.append(f"{name}: no matched agents")
    return report


scenario = deploy / "scenarios" / "t_junction.yaml"
check_report("t_junction", run("--predictor", "cv", "--scenario", str(scenario),
                                "--duration", "8", "--json"))
commonroad = deploy / "data" / "commonroad" / "USA_Peach-4_8_T-1.xml"
check_report("commonroad", run("--predictor", "cv", "--commonroad", str(commonroad), "--json"))

text = run("--predictor", "cv", "--commonroad", str(commonroad))
if text.returncode != 0 or "minADE" not in text.stdout:
    problems.append(f"text output: exit {text.returncode}, {text.stdout!r} {text.stderr!r}")

with tempfile.TemporaryDirectory() as tmp:
    bad_csv = pathlib.Path(tmp) / "bad_tracks.csv"
    bad_csv.write_text("scene_id,track_id,timestamp_s,type,x_m,y_m,heading_rad,speed_mps,"
                       "length_m,width_m\ns,1,0.0,car,abc,0,0,0,4,2\n")
    bad = run("--predictor", "cv", "--tracks-csv", str(bad_csv))
    for part in ("bad_tracks.csv:2", "x_m"):
        if part not in bad.stderr:
            problems.append(f"bad CSV: message lacks {part!r}: {bad.stderr!r}")
    if bad.returncode != 2:
        problems.append(f"bad CSV: exit {bad.returncode}, expected 2")

    bad_xml = pathlib.Path(tmp) / "bad_scenario.xml"
    bad_xml.write_text("<commonRoad><dynamicObstacle")
    bad = run("--predictor", "cv", "--commonroad", str(bad_xml))
    if bad.returncode != 2 or "bad_scenario.xml" not in bad.stderr:
        problems.append(f"bad XML: exit {bad.returncode}, {bad.stderr!r}")

    bad_yaml = pathlib.Path(tmp) / "bad_scenario.yaml"
    bad_yaml.write_text("name: x\nworld: generated\nduraton_s: 5\n")
    bad = run("--predictor", "cv", "--scenario", str(bad_yaml))
    if bad.returncode != 2 or "bad_scenario.yaml" not in bad.stderr or "duraton_s" not in bad.stderr:
        problems.append(f"bad scenario: exit {bad.returncode}, {bad.stderr!r}")

# Issue "Prediction I" acceptance, on the held-out seeds of the built-in suite: map beats
# cv on minADE and minFDE by >= 30 %, and its scene-consistent joint modes lower TOR
# against the same predictor's independent (marginal) modes.
suite = deploy / "scenarios" / "heldout_seeds.yaml"
cv = check_report("suite cv", run("--predictor", "cv", "--suite", str(suite), "--json"))
joint = check_report("suite map", run("--predictor", "map", "--suite", str(suite), "--json"))
with tempfile.TemporaryDirectory() as tmp:
    marginal_config = pathlib.Path(tmp) / "marginal.yaml"
    marginal_config.write_text("scene: {enabled: false}\n")
    marginal = check_report("suite map marginal",
                            run("--predictor", "map", "--predictor-config", str(marginal_config),
                                "--suite", str(suite), "--json"))
if cv and joint and marginal:
    print(f"held-out suite: cv minADE {cv['min_ade']:.3f} minFDE {cv['min_fde']:.3f} TOR {cv['tor']:.5f}; "
          f"map (joint) {joint['min_ade']:.3f} / {joint['min_fde']:.3f} TOR {joint['tor']:.5f}; "
          f"map (marginal) {marginal['min_ade']:.3f} / {marginal['min_fde']:.3f} TOR {marginal['tor']:.5f}")
    for key in ("min_ade", "min_fde"):
        if not joint[key] <= 0.7 * cv[key]:
            problems.append(f"held-out suite: map {key} {joint[key]:.3f} is not >= 30 % below cv's {cv[key]:.3f}")
    if not joint["tor"] < marginal["tor"]:
        problems.append(f"held-out suite: joint TOR {joint['tor']} not below marginal TOR {marginal['tor']}")

usage = run("--predictor", "nosuchpredictor", "--commonroad", str(commonroad))
if usage.returncode == 0:
    problems.append("an unknown predictor was accepted")
two = run("--predictor", "cv", "--commonroad", str(commonroad), "--scenario", str(scenario))
if two.returncode == 0:
    problems.append("two sources were accepted")

for p in problems:
    print("FAIL:", p)
sys.exit(1 if problems else 0)
