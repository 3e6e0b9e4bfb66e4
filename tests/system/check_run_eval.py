#!/usr/bin/env python3
"""System test: `cooperrisk run` on a short experiment writes metrics.json with every key
of the issue and a recording; the same run over DDS (`--bus cyclone`) gives the same
metrics; `cooperrisk eval` of that recording gives the same metrics;
the recording replayed over DDS (Fast DDS -> Cyclone) into `cooperrisk record` and
evaluated again still gives the same metrics (the round trip record -> replay -> eval).
Bad input: an unknown config key, a file that is not a recording, a missing file, each
exit 2 with a message naming it. No fixed sleeps: replay waits until its topics are
matched and, at the end, until every message is acknowledged; then the recorder is
stopped."""
import json
import math
import pathlib
import signal
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from metrics_compare import compare_rows  # noqa: E402

cli, deploy = sys.argv[1], pathlib.Path(sys.argv[2]).resolve()
problems = []
KEYS = ["scenario", "perception", "predictor", "frames", "ap50", "min_ade", "min_fde", "epa",
        "tor", "cr", "cr_risk_blind", "closed_loop_collisions", "latency_ms", "wall_s"]
LABELS = {"scenario", "perception", "predictor"}


def run(args, timeout=300):
    return subprocess.run([cli, *map(str, args)], capture_output=True, text=True, timeout=timeout)


def same(a, b, where, skip):
    compare_rows(a, b, where, skip, problems)


with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    config = tmp / "short.yaml"
    config.write_text(f"name: short\nscenario: {deploy / 'scenarios/t_junction.yaml'}\n"
                      "duration_s: 6\npredictor: map\nsnapshot_time_s: 2\n")
    live = run(["run", config, "--output", tmp / "live", "--record", tmp / "live.db"])
    if live.returncode != 0:
        sys.exit(f"run: exit {live.returncode}: {live.stderr}")
    metrics = json.loads((tmp / "live" / "metrics.json").read_text())
    row = metrics["runs"][0]
    missing = [k for k in KEYS if k not in row]
    if missing or "config" not in metrics or metrics["config"]["run"]["name"] != "short":
        problems.append(f"metrics.json: missing keys {missing}, config {metrics.get('config')}")
    for k in ["ap50", "min_ade", "min_fde", "epa", "tor", "cr", "cr_risk_blind"]:
        if not isinstance(row.get(k), (int, float)) or not math.isfinite(row[k]):
            problems.append(f"live {k} = {row.get(k)!r}: expected a finite number")
    if row.get("frames") != 60 or row.get("perception") != "v2x" or row.get("predictor") != "map":
        problems.append(f"live row labels: {[row.get(k) for k in ('frames', 'perception', 'predictor')]}")
    for f in ["report.md", "run_config.yaml", "figure3_cav1.png"]:
        if not (tmp / "live" / f).is_file():
            problems.append(f"run did not write {f}")

    evaluated = run(["eval", tmp / "live.db", "--json"])
    if evaluated.returncode != 0:
        problems.append(f"eval live.db: exit {evaluated.returncode}: {evaluated.stderr}")
    else:
        same(row, json.loads(evaluated.stdout)["runs"][0], "eval(live.db)", {"wall_s"})

    # Round trip over DDS: replay on Fast DDS, record on Cyclone, evaluate the new file.
    # The recorder subscribes transient-local: a volatile one loses what the replay writes
    # before the recorder's side has discovered the replay's writers (a Cyclone reader
    # starts at a Fast DDS writer's newest sample): 14 of 60 ticks once, in CI, under load.
    # It then receives the replay's history when it matches, however late; the replay
    # waits until every matched subscriber has acknowledged every message, and only then
    # is the recorder stopped (SIGINT; it records what has arrived and closes the file).
    domain = "83"
    rec = subprocess.Popen([cli, "record", "--bus", "cyclone", "--loopback", "--domain", domain,
                            "--transient-local", "-o", tmp / "replayed.db", "--duration", "240",
                            "--topic", "risk_blind/plan=Plan", "--json", "-q"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    rep = run(["replay", tmp / "live.db", "--bus", "fastdds", "--loopback", "--domain", domain,
               "--speed", "2", "--wait-match", "60", "--wait-ack", "60", "--json", "-q"])
    acknowledged = rep.returncode == 0 and json.loads(rep.stdout.strip().splitlines()[-1])["acknowledged"]
    if not acknowledged:
        problems.append(f"replay: not every message acknowledged: {rep.stdout} {rep.stderr}")
    rec.send_signal(signal.SIGINT)
    rec_out, rec_err = rec.communicate(timeout=60)
    if rep.returncode != 0 or rec.returncode != 0:
        problems.append(f"replay exit {rep.returncode}: {rep.stderr}; record exit {rec.returncode}: {rec_err}")
    else:
        again = run(["eval", tmp / "replayed.db", "--json"])
        if again.returncode != 0:
            problems.append(f"eval replayed.db: exit {again.returncode}: {again.stderr}")
        else:
            # The second recorder does not know the live run's labels (run metadata).
            same(row, json.loads(again.stdout)["runs"][0], "eval(replayed.db)", {"wall_s"} | LABELS)

    # The same run with its nodes talking over DDS (one Cyclone participant, loopback):
    # scored from its recording, the same perception, prediction and planning metrics.
    # Machine-dependent keys aside. DDS orders samples per topic only, so a planner can
    # see the risk node's tick report before that tick's map; it then waits for the map
    # (planner await_input_s), and the fallback plans are the same as in one process.
    dds = run(["run", config, "--output", tmp / "dds", "--bus", "cyclone", "--json"])
    if dds.returncode != 0:
        problems.append(f"run --bus cyclone: exit {dds.returncode}: {dds.stderr}")
    else:
        dds_row = json.loads(dds.stdout)["runs"][0]
        same(row, dds_row, "run --bus cyclone",
             {"wall_s", "latency_ms", "plan_solve_ms_mean"})
        print(f"over DDS: {dds_row['plan_fallbacks']} fallback plans of {dds_row['plans']}")

    # Bad input, each with exit 2 and a message naming the problem.
    (tmp / "typo.yaml").write_text("duration: 6\n")
    bad = run(["run", tmp / "typo.yaml", "--output", tmp / "typo"])
    if bad.returncode != 2 or "duration_s" not in bad.stderr or "typo.yaml" not in bad.stderr:
        problems.append(f"run with an unknown key: exit {bad.returncode}: {bad.stderr!r}")
    (tmp / "notes.db").write_text("hello\n")
    bad = run(["eval", tmp / "notes.db"])
    if bad.returncode != 2 or "notes.db: not a SQLite database" not in bad.stderr:
        problems.append(f"eval of a text file: exit {bad.returncode}: {bad.stderr!r}")
    bad = run(["eval", tmp / "absent.db"])
    if bad.returncode != 2 or "absent.db" not in bad.stderr:
        problems.append(f"eval of a missing file: exit {bad.returncode}: {bad.stderr!r}")

for p in problems:
    print("FAIL:", p)
print(f"live: AP {row.get('ap50')}, minADE {row.get('min_ade')}, EPA {row.get('epa')}, "
      f"CR {row.get('cr')} / blind {row.get('cr_risk_blind')}")
sys.exit(1 if problems else 0)
