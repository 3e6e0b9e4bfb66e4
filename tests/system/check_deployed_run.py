#!/usr/bin/env python3
"""System test: a run config run across processes equals the same run in one process.
`cooperrisk run` runs a short T-junction experiment in one process (in-process bus).
`cooperrisk deploy` writes the same run as one process per node (4 agents, fusion, risk,
4 planners, recorder, world in sim-time lock-step), `cooperrisk launch` runs it on DDS
(loopback) and `cooperrisk eval` scores its recording: every metric but the machine-
dependent ones (wall time, latencies, solve times) is equal, on Cyclone, on Fast DDS and
mixed (the vendor is the argument: one deployment per ctest test). No fixed sleeps: every
process ends after its last tick; the launcher ends when all have."""
import json
import pathlib
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from metrics_compare import compare_rows  # noqa: E402

cli, deploy, vendors, domain = sys.argv[1], pathlib.Path(sys.argv[2]).resolve(), sys.argv[3], sys.argv[4]
MACHINE_DEPENDENT = {"wall_s", "latency_ms", "plan_solve_ms_mean"}
problems = []


def run(args, timeout=300):
    return subprocess.run([cli, *map(str, args)], capture_output=True, text=True, timeout=timeout)


with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    config = tmp / "deployed.yaml"
    config.write_text(f"name: deployed\nscenario: {deploy / 'scenarios/t_junction.yaml'}\n"
                      "duration_s: 6\npredictor: map\nseed: 11\n")
    one = run(["run", config, "--output", tmp / "one", "--json", "--no-figures"])
    if one.returncode != 0:
        sys.exit(f"run: exit {one.returncode}: {one.stderr}")
    row = json.loads(one.stdout)["runs"][0]

    out = tmp / vendors
    d = run(["deploy", config, "--output", out, "--vendors", vendors, "--domain", domain])
    if d.returncode != 0:
        sys.exit(f"deploy: exit {d.returncode}: {d.stderr}")
    spec = (out / "deployment.yaml").read_text()
    launch = run(["launch", out / "deployment.yaml", "--summary-json", out / "launch.json"], timeout=400)
    if launch.returncode != 0:
        tail = "\n".join(launch.stderr.splitlines()[-80:])
        sys.exit(f"launch ({vendors}): exit {launch.returncode}:\n{tail}")
    summary = json.loads((out / "launch.json").read_text())
    evaluated = run(["eval", out / "recording.db", "--output", out, "--json"])
    if evaluated.returncode != 0:
        sys.exit(f"eval: exit {evaluated.returncode}: {evaluated.stderr}")
    deployed = json.loads(evaluated.stdout)["runs"][0]
    compare_rows(row, deployed, f"{vendors} deployment", MACHINE_DEPENDENT, problems)
    if not (out / "metrics.json").is_file():
        problems.append("eval --output did not write metrics.json")
    print(f"{vendors}: {len(summary.get('processes', []))} processes, AP {deployed.get('ap50')}, "
          f"minADE {deployed.get('min_ade')}, CR {deployed.get('cr')}, "
          f"{deployed.get('plan_fallbacks')} fallbacks of {deployed.get('plans')} plans "
          f"(one process: AP {row.get('ap50')}, CR {row.get('cr')})")

    # A second deploy into the same folder is refused without --force.
    again = run(["deploy", config, "--output", out])
    if again.returncode != 2 or "--force" not in again.stderr:
        problems.append(f"deploy over an existing deployment: exit {again.returncode}: {again.stderr!r}")

for p in problems:
    print("FAIL:", p)
sys.exit(1 if problems else 0)
