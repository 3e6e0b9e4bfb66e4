#!/usr/bin/env python3
"""System test: a run config run across processes equals the same run in one process.
`cooperrisk run` runs a short T-junction experiment in one process (in-process bus).
`cooperrisk deploy` writes the same run as one process per node (4 agents, fusion, risk,
4 planners, recorder, world in sim-time lock-step), `cooperrisk launch` runs it on DDS
(loopback) and `cooperrisk eval` scores its recording: every metric but the machine-
dependent ones (wall time, latencies, solve times) is equal, on Cyclone, on Fast DDS and
mixed (the vendor is the argument: one deployment per ctest test). No fixed sleeps: every
process ends after its last tick; the launcher ends when all have.

With a fifth argument `secured` the deployment runs with DDS Security: deploy first
refuses a PKI directory without the identities and names the make_pki.sh command that
creates them; the test runs that command, deploys again and checks the same metrics
(the secured processes authenticate, are granted their topics and encrypt)."""
import json
import pathlib
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from metrics_compare import compare_rows  # noqa: E402

cli, deploy, vendors, domain = sys.argv[1], pathlib.Path(sys.argv[2]).resolve(), sys.argv[3], sys.argv[4]
secured = len(sys.argv) > 5 and sys.argv[5] == "secured"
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
    security = []
    if secured:
        pki = tmp / "pki"
        security = ["--security", pki]
        refused = run(["deploy", config, "--output", out, "--vendors", vendors, "--domain", domain,
                       *security])
        lines = [line.strip() for line in refused.stderr.splitlines()]
        command = [line for line in lines if line.startswith("deploy/security/make_pki.sh ")]
        if refused.returncode == 0 or not command:
            sys.exit(f"deploy --security without a PKI: exit {refused.returncode}: {refused.stderr!r}")
        script, *arguments = command[0].split()
        made = subprocess.run(["bash", deploy.parent / script, *arguments], capture_output=True,
                              text=True, timeout=120)
        if made.returncode != 0:
            sys.exit(f"{command[0]}: exit {made.returncode}: {made.stderr}")
        print(f"PKI: {len(arguments) - 1} identities ({' '.join(arguments[1:])})")
    d = run(["deploy", config, "--output", out, "--vendors", vendors, "--domain", domain, "--force",
             *security])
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
    label = f"{'secured ' if secured else ''}{vendors} deployment"
    compare_rows(row, deployed, label, MACHINE_DEPENDENT, problems)
    if secured:
        profiles = list(out.glob("dds_*.yaml"))
        if not profiles or any("permissions:" not in p.read_text() for p in profiles):
            problems.append(f"not every DDS profile of the secured deployment has security: {profiles}")
    if not (out / "metrics.json").is_file():
        problems.append("eval --output did not write metrics.json")
    print(f"{label}: {len(summary.get('processes', []))} processes, AP {deployed.get('ap50')}, "
          f"minADE {deployed.get('min_ade')}, CR {deployed.get('cr')}, "
          f"{deployed.get('plan_fallbacks')} fallbacks of {deployed.get('plans')} plans "
          f"(one process: AP {row.get('ap50')}, CR {row.get('cr')})")

    # A second deploy into the same folder is refused without --force.
    again = run(["deploy", config, "--output", out, *security])
    if again.returncode != 2 or "--force" not in again.stderr:
        problems.append(f"deploy over an existing deployment: exit {again.returncode}: {again.stderr!r}")

for p in problems:
    print("FAIL:", p)
sys.exit(1 if problems else 0)
