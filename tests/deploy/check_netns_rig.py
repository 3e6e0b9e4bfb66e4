#!/usr/bin/env python3
"""Multi-host rig test: the default experiment (deploy/experiments/default.yaml, cut to
10 simulated seconds to keep the suite short) as a deployment of one process per node, each in its own network
namespace on one bridge (deploy/netns/rig.sh), with unicast peers, multicast off and
mixed vendors (`cooperrisk deploy --netns --vendors mixed`). Every planner receives risk
maps of its ego and publishes plans at every tick, and the metrics of the recording equal
those of the same run in one process. Skipped (exit 77) with the reason where network
namespaces cannot be created (not root, no iproute2, no permission)."""
import contextlib
import json
import pathlib
import sqlite3
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "system"))
from metrics_compare import compare_rows  # noqa: E402

cli, deploy, domain = sys.argv[1], pathlib.Path(sys.argv[2]).resolve(), sys.argv[3]
rig = deploy / "netns" / "rig.sh"
MACHINE_DEPENDENT = {"wall_s", "latency_ms", "plan_solve_ms_mean"}
SECONDS = 10
TICKS = 10 * SECONDS
problems = []

check = subprocess.run([rig, "check"], capture_output=True, text=True)
if check.returncode != 0:
    print(f"SKIP: {check.stderr.strip()}")
    sys.exit(77)


def run(args, timeout=600):
    return subprocess.run([*map(str, args)], capture_output=True, text=True, timeout=timeout)


with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    experiment = tmp / "default_short.yaml"
    experiment.write_text((deploy / "experiments" / "default.yaml").read_text()
                          .replace("duration_s: 20", f"duration_s: {SECONDS}"))
    if f"duration_s: {SECONDS}" not in experiment.read_text():
        sys.exit("deploy/experiments/default.yaml: no 'duration_s: 20' line to shorten")
    one = run([cli, "run", experiment, "--output", tmp / "one", "--json", "--no-figures"])
    if one.returncode != 0:
        sys.exit(f"run: exit {one.returncode}: {one.stderr}")
    row = json.loads(one.stdout)["runs"][0]

    out = tmp / "rig"
    d = run([cli, "deploy", experiment, "--output", out, "--vendors", "mixed", "--netns",
             "--domain", domain])
    if d.returncode != 0:
        sys.exit(f"deploy --netns: exit {d.returncode}: {d.stderr}")
    plan = [line.split() for line in (out / "netns.tsv").read_text().splitlines()
            if line and not line.startswith("#")]
    launch = run([rig, "run", out / "netns.tsv", "--", cli, "launch", out / "deployment.yaml",
                  "--summary-json", out / "launch.json"], timeout=900)
    if launch.returncode != 0:
        tail = "\n".join(launch.stderr.splitlines()[-40:])
        sys.exit(f"launch across namespaces: exit {launch.returncode}:\n{tail}")
    left = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    if any(f"{ns}" in left.split() for kind, ns, _ in plan if kind == "ns"):
        problems.append(f"rig.sh left namespaces behind: {left}")

    with contextlib.closing(sqlite3.connect(out / "recording.db")) as c:
        maps = dict(c.execute("SELECT ego_id, COUNT(*) FROM risk_map GROUP BY ego_id"))
        plans = dict(c.execute("SELECT ego_id, COUNT(*) FROM plan WHERE status = 0 GROUP BY ego_id"))
    for ego in ("cav1", "cav2"):
        if maps.get(ego, 0) < TICKS or plans.get(ego, 0) < TICKS:
            problems.append(f"{ego}: {maps.get(ego, 0)} risk maps and {plans.get(ego, 0)} ok plans "
                            f"on v2x/plan, expected {TICKS} each")

    evaluated = run([cli, "eval", out / "recording.db", "--json"])
    if evaluated.returncode != 0:
        sys.exit(f"eval: exit {evaluated.returncode}: {evaluated.stderr}")
    rigged = json.loads(evaluated.stdout)["runs"][0]
    compare_rows(row, rigged, "netns rig", MACHINE_DEPENDENT, problems)
    summary = json.loads((out / "launch.json").read_text())
    print(f"rig: {len(plan) - 1} namespaces, {len(summary.get('processes', []))} processes, "
          f"AP {rigged.get('ap50')}, CR {rigged.get('cr')}, {rigged.get('plans')} plans "
          f"({rigged.get('plan_fallbacks')} fallbacks), wall {rigged.get('wall_s')}")

for p in problems:
    print("FAIL:", p)
sys.exit(1 if problems else 0)
