#!/usr/bin/env python3
"""Soak test: the shipped default deployment (deploy/deployments/default.yaml: world at
10 Hz in wall time, 4 agents, fusion, risk, 2 planners, recorder; Cyclone on loopback)
for SECONDS of wall time (under COOPERRISK_TEST_SLOWDOWN, tests/system/slowdown.py, the
world runs slower: SECONDS x real_time_factor of sim time), plus PEERS extra participants that follow the clock (`cooperrisk watch
--participants K` processes, up to 22 participants each), so the domain holds 10 + 1
(launcher) + PEERS participants. Usage:

  check_soak.py COOPERRISK DEPLOY_DIR DOMAIN SECONDS [PEERS] [--report FILE]

The suite runs 60 s (ctest system_soak_60s); the on-demand run is 600 s with 88 peers
(100 participants; docs/reliability.md, "Soak"). Checked:
  * every process and every peer exits 0, the launcher too;
  * no loss on the reliable streams: the recorder's v2x/clock and v2x/ground_truth
    have no gap after their first sample; every peer received every clock tick
    from its first one on, in order (its --json summary; it stops after 10 x SECONDS
    - 300 ticks, times real_time_factor); each planner's recorded plans, and
    fusion's recorded views, are at least its own final published count minus
    what it published before the recorder matched it (at most 5, at start-up);
  * resident memory (VmRSS, sampled every second) of every process flat after warm-up
    (the first third of the run): the median of the last sixth is below 1.05 x the
    median of the sixth after warm-up;
  * latency stable: the end-to-end latency of the ok plans (planner's write time of the
    plan - the world's write time of the clock of the tick its inputs were captured at;
    writers' stamps only) has a p99 in the last third of the run below 2 x the p99 of
    the middle third + 5 ms.
"""
import contextlib
import json
import os
import pathlib
import signal
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import threading
import time

import yaml

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from slowdown import REAL_TIME_FACTOR, SLOWDOWN, announce, wall  # noqa: E402

args = [a for a in sys.argv[1:] if not a.startswith("--report")]
report_file = None
if "--report" in sys.argv:
    report_file = pathlib.Path(sys.argv[sys.argv.index("--report") + 1])
    args = [a for a in args if a != str(report_file)]
cooperrisk, deploy, domain, seconds = args[0], pathlib.Path(args[1]).resolve(), int(args[2]), float(args[3])
peers = int(args[4]) if len(args) > 4 else 0
deployments = deploy / "deployments"
problems = []


# An `asan` preset build (the binaries link libasan).
sanitized = "libasan" in subprocess.run(["ldd", cooperrisk], capture_output=True, text=True).stdout


def process_env():
    """The environment of every process. Under AddressSanitizer freed blocks wait in a
    quarantine (256 MiB per process by default) before they are reused, so resident
    memory grows by design until it is full: the soak's processes run without it, so
    that the memory check sees the program's own growth. Every other ASan check stays
    on; use-after-free detection is the rest of the suite's."""
    env = dict(os.environ)
    if sanitized:
        options = [o for o in env.get("ASAN_OPTIONS", "").split(":") if o]
        env["ASAN_OPTIONS"] = ":".join(options + ["quarantine_size_mb=0", "thread_local_quarantine_size_kb=0"])
    return env



def rss_kib(pid):
    try:
        for line in pathlib.Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except OSError:
        return None
    return None


def children(pid):
    out = []
    for task in pathlib.Path(f"/proc/{pid}/task").glob("*"):
        try:
            out += [int(c) for c in (task / "children").read_text().split()]
        except OSError:
            pass
    return out


def p99(values):
    if not values:
        return None
    s = sorted(values)
    return s[max(0, int(round(0.99 * len(s))) - 1)]


# The latency's stability is checked unless a sanitized build runs at full speed.
latency_checked = not sanitized or SLOWDOWN > 1.0
announce()
with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    # The scenario, long enough for the run; every role config pointed at it.
    scenario = yaml.safe_load((deploy / "scenarios" / "crossroad_signal.yaml").read_text())
    sim_seconds = seconds * REAL_TIME_FACTOR
    scenario["duration_s"] = sim_seconds + 30
    (tmp / "scenario.yaml").write_text(yaml.safe_dump(scenario))
    d = yaml.safe_load((deployments / "default.yaml").read_text())
    # Discovery of 100 participants on 2 cores takes a while: a generous ready timeout.
    d.update(loopback=True, domain=domain, duration_s=seconds + 20, stop_grace_s=10,
             ready_timeout_s=wall(180))
    d["dds"] = str((deployments / d["dds"]).resolve())
    for p in d["processes"]:
        role_config = yaml.safe_load((deployments / p["config"]).read_text())
        if "scenario" in role_config and p["role"] != "recorder":
            role_config["scenario"] = str(tmp / "scenario.yaml")
        if p["role"] == "recorder":
            role_config["output"] = str(tmp / "soak.db")
        if p["role"] == "world":
            role_config["duration_s"] = sim_seconds
            role_config["real_time_factor"] = REAL_TIME_FACTOR
        (tmp / f"{p['name']}.yaml").write_text(yaml.safe_dump(role_config))
        p["config"] = str(tmp / f"{p['name']}.yaml")
        p["restart"] = "never"
    (tmp / "deployment.yaml").write_text(yaml.safe_dump(d))
    names = [p["name"] for p in d["processes"]]

    # The peers first. Under the load of 100 participants starting on 2 cores a peer may
    # join the clock up to 30 s late: it stops after (10 x SECONDS - 300) x
    # real_time_factor ticks.
    peer_ticks_required = max(10, int((seconds * 10 - 300) * REAL_TIME_FACTOR))
    env = process_env()
    per_process = 22
    sizes = [min(per_process, peers - i) for i in range(0, peers, per_process)]
    peer_procs = [subprocess.Popen([cooperrisk, "watch", "--bus", "cyclone", "--loopback", "--domain",
                                    str(domain), "--json", "--ticks", str(peer_ticks_required),
                                    "--timeout", str(seconds + wall(240)), "--participants", str(n)],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
                  for n in sizes]
    launch = subprocess.Popen([cooperrisk, "launch", str(tmp / "deployment.yaml"), "--summary-json",
                               str(tmp / "summary.json")], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True, env=env)
    log = []
    threading.Thread(target=lambda: log.extend(launch.stderr), daemon=True).start()
    threading.Thread(target=lambda: launch.stdout.read(), daemon=True).start()

    samples = {}  # pid -> [(t, rss_kib)]
    started = time.monotonic()
    while launch.poll() is None:
        now = time.monotonic() - started
        for pid in children(launch.pid):
            r = rss_kib(pid)
            if r is not None:
                samples.setdefault(pid, []).append((now, r))
        time.sleep(1.0)
    wall_s = time.monotonic() - started
    if launch.returncode != 0:
        problems.append(f"launcher exit {launch.returncode}: " + "".join(log[-30:]))
        for proc in peer_procs:
            proc.send_signal(signal.SIGINT)

    peer_results = []
    for proc in peer_procs:
        try:
            out, err = proc.communicate(timeout=wall(60))
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGINT)
            out, err = proc.communicate(timeout=30)
        lines = out.strip().splitlines()
        if lines:
            peer_results.append(json.loads(lines[-1]))
        if proc.returncode != 0:
            problems.append(f"peer exit {proc.returncode}: {err[-300:]!r} {lines[-1] if lines else ''}")

    summary = json.loads((tmp / "summary.json").read_text())
    by_pid = {}
    for p in summary["processes"]:
        if p.get("exit_code") != 0:
            problems.append(f"{p['name']}: exit {p.get('exit_code')}")
        for pid in p.get("pids", []):
            by_pid[pid] = p["name"]

    # Memory: flat after warm-up.
    memory = {}
    for pid, series in samples.items():
        name = by_pid.get(pid, str(pid))
        run = [(t, r) for t, r in series if t <= wall_s]
        if len(run) < 12:
            continue
        end = run[-1][0]
        after_warm = [r for t, r in run if end / 3 <= t < end / 2]
        last = [r for t, r in run if t >= end * 5 / 6]
        if not after_warm or not last:
            continue
        base, final = statistics.median(after_warm), statistics.median(last)
        growth = final / base - 1.0
        memory[name] = {"after_warm_up_mib": round(base / 1024, 1), "end_mib": round(final / 1024, 1),
                        "growth": round(growth, 4)}
        if growth >= 0.05:
            problems.append(f"{name}: resident memory grew {100 * growth:.1f} % after warm-up "
                            f"({base / 1024:.1f} -> {final / 1024:.1f} MiB)")
    if len(memory) < len(names):
        problems.append(f"memory sampled for {sorted(memory)} only, expected {names}")

    with contextlib.closing(sqlite3.connect(tmp / "soak.db")) as c:
        counts = {}
        for table, key in (("clock", "sim_time_ns"), ("ground_truth", "frame")):
            values = [v for (v,) in c.execute(f"SELECT {key} FROM {table} ORDER BY {key}")]
            steps = {b - a for a, b in zip(values, values[1:])}
            counts[table] = len(values)
            expected_step = 100_000_000 if table == "clock" else 1
            if not values or steps - {expected_step}:
                problems.append(f"recorded {table}: {len(values)} samples, gaps {sorted(steps - {expected_step})[:5]}")
        final = {}
        for node, name, value in c.execute(
                "SELECT s.node_name, c.name, MAX(c.value) FROM counter c JOIN status s ON c.parent_id = s.id "
                "WHERE (c.name = 'plans' AND s.node_name LIKE 'planner_%') OR "
                "(c.name = 'views' AND s.node_name = 'fusion') GROUP BY s.node_name, c.name"):
            final[(node, name)] = value
        recorded_plans = dict(c.execute("SELECT ego_id, COUNT(*) FROM plan GROUP BY ego_id"))
        recorded_views = c.execute("SELECT COUNT(*) FROM fused_objects").fetchone()[0]
        for (node, name), value in final.items():
            got = recorded_views if name == "views" else recorded_plans.get(node.replace("planner_", ""), 0)
            if got < value - 5:
                problems.append(f"{node}: published {value} {name}, {got} recorded")
        counts["plans"] = recorded_plans
        counts["views"] = recorded_views
        counts["published"] = {f"{n}.{k}": v for (n, k), v in final.items()}
        t0, t1 = c.execute("SELECT MIN(receive_time_ns), MAX(receive_time_ns) FROM messages").fetchone()
        if t0 is None:
            print("".join(log[-40:]))
            sys.exit("FAIL: the recording is empty")
        third = (t1 - t0) / 3
        # End to end, from writers' stamps only (the recorder's own backlog does not count):
        # the wall time a planner wrote its plan minus the wall time the world wrote the
        # clock of the tick the plan's inputs were captured at (as the launcher's summary).
        latency = {}
        for topic in ("v2x/plan",):
            rows = c.execute(
                "SELECT p.source_time_ns, (p.source_time_ns - k.source_time_ns) / 1e6 FROM plan p "
                "JOIN clock k ON k.sim_time_ns = p.capture_stamp_ns WHERE p.topic = ? AND p.status = 0",
                (topic,)).fetchall()
            middle = [l for t, l in rows if t0 + third <= t < t0 + 2 * third]
            end = [l for t, l in rows if t >= t0 + 2 * third]
            latency[topic] = {"e2e_p99_middle_ms": p99(middle), "e2e_p99_end_ms": p99(end),
                              "e2e_p50_ms": statistics.median([l for _, l in rows]) if rows else None,
                              "n": len(rows)}
            if not middle or not end:
                problems.append(f"{topic}: no end-to-end latencies ({len(rows)} plans)")
            elif p99(end) > 2 * p99(middle) + 5 and latency_checked:
                # Under the sanitizers the processes need 2-3x the CPU, more than two
                # cores have at 10 Hz with 100 participants: the queues grow, so the
                # latency's stability says nothing there unless the world runs slower
                # (COOPERRISK_TEST_SLOWDOWN; else reported, not checked).
                problems.append(f"{topic}: end-to-end p99 rose from {p99(middle):.1f} to {p99(end):.1f} ms")

    peer_ticks = [r["followers_min_ticks"] for r in peer_results]
    for r in peer_results:
        if r["out_of_order"] != 0 or r["ticks_received"] != r["last_tick"] - r["first_tick"] + 1 \
                or r["followers_gaps"] != 0:
            problems.append(f"a peer missed clock ticks: {r}")
    result = {"seconds": seconds, "wall_s": round(wall_s, 1), "participants": len(names) + 1 + peers,
              "peer_processes": len(sizes),
              "peers": peers, "peer_ticks_min": min(peer_ticks, default=None), "counts": counts,
              "memory": memory, "latency": latency,
              "latency_checked": latency_checked, "slowdown": SLOWDOWN,
              "end_to_end": summary.get("end_to_end"), "problems": problems}
    text = json.dumps(result, indent=1)
    if report_file:
        report_file.write_text(text)
    print(text)

for p in problems:
    print("FAIL:", p)
sys.exit(1 if problems else 0)
