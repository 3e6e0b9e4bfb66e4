#!/usr/bin/env python3
"""System test of `cooperrisk launch` (tools/src/launch_command.cpp) with the shipped
deployment files (deploy/deployments/default.yaml, mixed_vendor.yaml) on loopback, the
recorder writing to a temporary file. Usage:

  check_launch.py COOPERRISK PLANNER_EXE DEPLOY_DIR default|kill_rsu|kill_risk|not_ready

default    the default deployment for duration_s = 10 wall seconds: every process ready,
           the recording holds risk maps and plans of both CAVs, every process exits 0,
           the launcher exits 0; per-stage and end-to-end latencies are in the summary.
kill_rsu   mixed vendors; rsu1 (restart: never) is SIGKILLed once all are ready, then
           rsu2 (restart: on-failure): rsu2 is restarted and ready again, the fusion
           keeps publishing after the kills, no other process fails; the launcher exits
           1 (rsu1's last exit is not clean) and its summary says so.
kill_risk  once both planners published 10 ok plans (read from the live recording), the
           risk service (restart: on-failure, restart_delay_s 3) is SIGKILLed: both
           planners publish fallback plans within their max_input_age_s of the last risk
           map's stamp (no ok plan over an older map), and normal plans again once the restarted risk service is ready.

not_ready  a planner alone (no world: no Status) is stopped after ready_timeout_s, exit 1
           naming it; a mistyped key in the file exits 2 before anything starts.

Every wait is on a condition with a deadline; the pids come from the launcher's
"started NAME (pid N)" lines. Under COOPERRISK_TEST_SLOWDOWN (tests/system/slowdown.py)
the world runs that many times slower, and the durations, waits and the risk service's
restart delay are that many times longer."""
import contextlib
import json
import os
import pathlib
import re
import signal
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time

import yaml

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from slowdown import REAL_TIME_FACTOR, announce, wall  # noqa: E402

cooperrisk, planner_exe, deploy, mode = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3]).resolve(), sys.argv[4]
deployments = deploy / "deployments"
DOMAIN = 120 + os.getpid() % 80
problems = []


class Launch:
    """`cooperrisk launch` running; stderr read on a thread (the launcher's lines)."""

    def __init__(self, deployment, summary):
        self.proc = subprocess.Popen([cooperrisk, "launch", str(deployment), "--summary-json", str(summary)],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.lines = []
        self.pids = {}
        self.cond = threading.Condition()
        threading.Thread(target=self._read, args=(self.proc.stderr,), daemon=True).start()
        self.stdout_lines = []
        threading.Thread(target=self._collect, daemon=True).start()

    def _read(self, stream):
        for line in stream:
            m = re.match(r"cooperrisk launch: started (\S+) \(pid (\d+)\)", line)
            with self.cond:
                self.lines.append(line)
                if m:
                    self.pids[m.group(1)] = int(m.group(2))
                self.cond.notify_all()

    def _collect(self):
        for line in self.proc.stdout:
            self.stdout_lines.append(line)

    def wait_line(self, pattern, deadline_s, start=0):
        """Index of the first launcher line from `start` matching `pattern`, else None."""
        end = time.monotonic() + deadline_s
        with self.cond:
            while True:
                for i in range(start, len(self.lines)):
                    if re.search(pattern, self.lines[i]):
                        return i
                left = end - time.monotonic()
                if left <= 0 or self.proc.poll() is not None:
                    return None
                self.cond.wait(timeout=min(left, 0.2))

    def wait(self, deadline_s):
        try:
            return self.proc.wait(timeout=deadline_s)
        except subprocess.TimeoutExpired:
            self.proc.send_signal(signal.SIGINT)
            return self.proc.wait(timeout=30)

    def launcher_log(self):
        return "".join(l for l in self.lines if l.startswith("cooperrisk launch:"))


def deployment_file(tmp, shipped, duration_s, changes):
    """The shipped deployment, paths made absolute, on loopback with a private domain, the
    recorder writing to tmp; `changes` maps a process name to keys to set."""
    d = yaml.safe_load((deployments / shipped).read_text())
    d.update(loopback=True, domain=DOMAIN, duration_s=wall(duration_s), stop_grace_s=10)
    d["dds"] = str((deployments / d["dds"]).resolve())
    # The world's own config, at this build's real-time factor.
    world_config = deployments / next(p["config"] for p in d["processes"] if p["role"] == "world")
    world = yaml.safe_load(world_config.read_text())
    world["scenario"] = str((world_config.parent / world["scenario"]).resolve())
    world["real_time_factor"] = REAL_TIME_FACTOR
    (tmp / "world.yaml").write_text(yaml.safe_dump(world))
    rec = yaml.safe_load((deployments / "default" / "recorder_host.yaml").read_text())
    rec["output"] = str(tmp / "run.db")
    (tmp / "recorder.yaml").write_text(yaml.safe_dump(rec))
    for p in d["processes"]:
        p["config"] = str(tmp / f"{p['role']}.yaml") if p["role"] in ("recorder", "world") \
            else str((deployments / p["config"]).resolve())
        p.update(changes.get(p["name"], {}))
    out = tmp / "deployment.yaml"
    out.write_text(yaml.safe_dump(d))
    return out, [p["name"] for p in d["processes"]]


def recording(db):
    with contextlib.closing(sqlite3.connect(db)) as c:
        meta = dict(c.execute("SELECT key, value FROM run_metadata"))
        maps = dict(c.execute("SELECT ego_id, COUNT(*) FROM risk_map GROUP BY ego_id"))
        # The planner's deadline is on the input's stamp (the tick it predicts from), which
        # a Plan does not carry: its capture stamp -> the recorded map's stamp.
        map_stamp = {(e, cap): st for e, st, cap in c.execute(
            "SELECT ego_id, stamp_ns, capture_stamp_ns FROM risk_map")}
        plans = {}
        for ego, stamp, capture, status in c.execute(
                "SELECT ego_id, stamp_ns, capture_stamp_ns, status FROM plan ORDER BY stamp_ns, id"):
            plans.setdefault(ego, []).append((stamp, capture, status))
        fused_times = [t for (t,) in c.execute(
            "SELECT receive_time_ns FROM messages WHERE topic = 'v2x/fused_objects' ORDER BY receive_time_ns")]
    return meta, maps, plans, fused_times, map_stamp


def wait_ok_plans(db, n, deadline_s):
    """Waits until the live recording holds >= n ok plans of each CAV (the recorder commits
    every commit_interval_ms; read with a busy timeout). True on success."""
    end = time.monotonic() + deadline_s
    while time.monotonic() < end:
        with contextlib.suppress(sqlite3.Error):
            with contextlib.closing(sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=2)) as c:
                ok = dict(c.execute("SELECT ego_id, COUNT(*) FROM plan WHERE status = 0 GROUP BY ego_id"))
            if ok.get("cav1", 0) >= n and ok.get("cav2", 0) >= n:
                return True
        time.sleep(0.2)  # polling the recording file for the condition, not a fixed wait
    return False


def check_summary(summary, names, expect_code, expect_exits):
    s = json.loads(summary.read_text())
    if s["exit_code"] != expect_code:
        problems.append(f"summary exit_code {s['exit_code']}, expected {expect_code}")
    by_name = {p["name"]: p for p in s["processes"]}
    if sorted(by_name) != sorted(names):
        problems.append(f"summary processes {sorted(by_name)}, expected {sorted(names)}")
    for name, p in by_name.items():
        want = expect_exits.get(name, (0, 0))
        if (p["exit_code"], p["restarts"]) != want:
            problems.append(f"{name}: exit {p['exit_code']} after {p['restarts']} restarts, expected {want}: {p}")
        if not p["ready_after_s"]:
            problems.append(f"{name}: never ready")
    return s


def report(s):
    ready = max(p["ready_after_s"][0] for p in s["processes"])
    e2e = ", ".join(f"{e['ego']} p50 {e['p50_s'] * 1e3:.0f} ms p99 {e['p99_s'] * 1e3:.0f} ms (n={e['count']})"
                    for e in s["end_to_end"])
    print(f"slowest first ready {ready:.2f} s after its start; {len(s['stages'])} node stages; end to end: {e2e}")
    print(f"plans seen by the launcher: {s['plans']}")


announce()
with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    summary = tmp / "summary.json"
    t_start = time.monotonic()
    if mode == "default":
        deployment, names = deployment_file(tmp, "default.yaml", 10, {})
        launch = Launch(deployment, summary)
        code = launch.wait(wall(90))
        if code != 0:
            problems.append(f"launcher exit {code}, expected 0:\n{launch.launcher_log()}")
        if launch.wait_line(rf"all {len(names)} processes ready", 0) is None:
            problems.append("no 'all processes ready' line")
        if not any(l.startswith("[fusion] ") for l in launch.lines + launch.stdout_lines):
            problems.append("no [fusion]-prefixed output line")
        s = check_summary(summary, names, 0, {})
        nodes = {st["node"] for st in s["stages"]}
        for node in ("cav1", "rsu1", "planner_cav1", "planner_cav2"):
            if node not in nodes:
                problems.append(f"no stage latency of {node} in the summary: {sorted(nodes)}")
        if {e["ego"] for e in s["end_to_end"]} != {"cav1", "cav2"}:
            problems.append(f"end-to-end latency not derived for both CAVs: {s['end_to_end']}")
        meta, maps, plans, _, _ = recording(tmp / "run.db")
        if meta.get("closed_cleanly") != "1":
            problems.append(f"recording not closed cleanly: {meta}")
        for ego in ("cav1", "cav2"):
            ok = sum(1 for p in plans.get(ego, []) if p[2] == 0)
            if maps.get(ego, 0) < 5 or ok < 5:
                problems.append(f"{ego}: {maps.get(ego, 0)} risk maps, {ok} ok plans recorded, expected >= 5 each")
        report(s)
        print(f"recorded risk maps {maps}, plans {{ego: len}} {({e: len(v) for e, v in plans.items()})}")

    elif mode == "kill_rsu":
        deployment, names = deployment_file(tmp, "mixed_vendor.yaml", 14, {
            "rsu1": {"restart": "never"}, "rsu2": {"restart": "on-failure", "max_restarts": 2,
                                                   "restart_delay_s": 0.2}})
        launch = Launch(deployment, summary)
        at = launch.wait_line(rf"all {len(names)} processes ready", wall(75))
        if at is None:
            problems.append(f"not all ready:\n{launch.launcher_log()}")
        else:
            kill_ns = time.time_ns()
            os.kill(launch.pids["rsu1"], signal.SIGKILL)
            if launch.wait_line(r"rsu1 \(pid \d+\) killed by SIGKILL: not restarted \(restart: never\)", wall(10), at) is None:
                problems.append(f"rsu1's SIGKILL not reported:\n{launch.launcher_log()}")
            old = launch.pids["rsu2"]
            os.kill(old, signal.SIGKILL)
            if launch.wait_line(r"rsu2 \(pid \d+\) killed by SIGKILL: restarting", wall(10), at) is None:
                problems.append(f"rsu2's restart not reported:\n{launch.launcher_log()}")
            if launch.wait_line(r"rsu2 ready again", wall(40), at) is None:
                problems.append(f"rsu2 not ready again after its restart:\n{launch.launcher_log()}")
            elif launch.pids["rsu2"] == old:
                problems.append("rsu2 ready again but no new pid reported")
        code = launch.wait(wall(60))
        if code != 1:
            problems.append(f"launcher exit {code}, expected 1 (rsu1 killed, not restarted):\n{launch.launcher_log()}")
        s = check_summary(summary, names, 1, {"rsu1": (137, 0), "rsu2": (0, 1)})
        rsu2 = next(p for p in s["processes"] if p["name"] == "rsu2")
        if len(rsu2["ready_after_s"]) != 2 or len(rsu2["pids"]) != 2:
            problems.append(f"rsu2: expected two runs, both ready: {rsu2}")
        if at is not None:
            _, _, _, fused, _ = recording(tmp / "run.db")
            after = [t for t in fused if t > kill_ns + 2_000_000_000]
            if len(after) < 10:
                problems.append(f"fusion: {len(after)} fused_objects more than 2 s after rsu1's kill, expected >= 10")
            print(f"fused_objects recorded more than 2 s after the kill: {len(after)} of {len(fused)}")
        report(s)

    elif mode == "kill_risk":
        deployment, names = deployment_file(tmp, "default.yaml", 20, {
            "risk": {"restart": "on-failure", "max_restarts": 1, "restart_delay_s": wall(3.0)}})
        max_age = {}
        for ego in ("cav1", "cav2"):
            cfg = yaml.safe_load(subprocess.run(
                [planner_exe, "--config", str(deployments / "default" / f"planner_{ego}.yaml"), "--print-config"],
                check=True, capture_output=True, text=True).stdout)
            max_age[ego] = float(cfg["max_input_age_s"])
        launch = Launch(deployment, summary)
        at = launch.wait_line(rf"all {len(names)} processes ready", wall(75))
        if at is None:
            problems.append(f"not all ready:\n{launch.launcher_log()}")
        elif not wait_ok_plans(tmp / "run.db", 10, wall(40)):
            problems.append("the planners published no 10 ok plans each before the kill")
        else:
            os.kill(launch.pids["risk"], signal.SIGKILL)
            if launch.wait_line(r"risk ready again", wall(40), at) is None:
                problems.append(f"risk not ready again after its restart:\n{launch.launcher_log()}")
        code = launch.wait(wall(90))
        if code != 0:
            problems.append(f"launcher exit {code}, expected 0 (risk restarted, then stopped cleanly):\n"
                            f"{launch.launcher_log()}")
        s = check_summary(summary, names, 0, {"risk": (0, 1)})
        _, _, plans, _, map_stamp = recording(tmp / "run.db")
        tick_ns = 100_000_000
        for ego in ("cav1", "cav2"):
            seq = plans.get(ego, [])
            first_ok = next((i for i, p in enumerate(seq) if p[2] == 0), None)
            if first_ok is None:
                problems.append(f"{ego}: no ok plan at all")
                continue
            # The longest run of fallback plans after planning started: the risk outage.
            best, i = None, first_ok
            while i < len(seq):
                if seq[i][2] == 1:
                    j = i
                    while j < len(seq) and seq[j][2] == 1:
                        j += 1
                    if best is None or j - i > best[1] - best[0]:
                        best = (i, j)
                    i = j
                else:
                    i += 1
            if best is None:
                statuses = [p[2] for p in seq]
                problems.append(f"{ego}: no fallback plan after the risk service was killed: statuses {statuses}")
                continue
            # The deadline itself: no ok plan over an input older than max_input_age_s.
            stale = [p for p in seq if p[2] == 0 and (p[0] - map_stamp.get((ego, p[1]), p[1])) / 1e9
                     > max_age[ego] + 1e-6]
            if stale:
                problems.append(f"{ego}: {len(stale)} ok plans over inputs older than max_input_age_s, e.g. {stale[0]}")
            # The switch: the first fallback of the outage at the planner's first tick past the
            # deadline (one tick of granularity, one more if the planner skipped a tick under load).
            last_ok = seq[best[0] - 1]
            deadline = (seq[best[0]][0] - map_stamp.get((ego, last_ok[1]), last_ok[1])) / 1e9
            resumed = sum(1 for p in seq[best[1]:] if p[2] == 0)
            print(f"{ego}: {best[1] - best[0]} fallback plans, the first {deadline:.2f} s after the last risk "
                  f"map's stamp (max_input_age_s {max_age[ego]}); {resumed} ok plans after")
            if deadline > max_age[ego] + 2 * tick_ns / 1e9 + 1e-6:
                problems.append(f"{ego}: fallback {deadline:.3f} s after the last input, expected <= "
                                f"max_input_age_s {max_age[ego]} + two ticks")
            if resumed < 3:
                problems.append(f"{ego}: {resumed} ok plans after the fallback run, expected >= 3")
        report(s)
    elif mode == "not_ready":
        # A planner alone never reports on v2x/status (no world ticks): the launcher stops it
        # after ready_timeout_s and exits 1 naming it. A mistyped key: exit 2, nothing started.
        planner = {"name": "lonely", "role": "planner", "bus": "cyclone",
                   "config": str(deployments / "default" / "planner_cav1.yaml")}
        good = tmp / "lonely.yaml"
        good.write_text(yaml.safe_dump({"loopback": True, "domain": DOMAIN, "ready_timeout_s": 3,
                                        "processes": [planner]}))
        launch = Launch(good, summary)
        code = launch.wait(wall(60))
        if code != 1 or launch.wait_line(r"not ready within ready_timeout_s = 3 s: lonely$", 0) is None:
            problems.append(f"not-ready run: exit {code}, expected 1 naming 'lonely':\n{launch.launcher_log()}")
        s = json.loads(summary.read_text())
        if s["ready"] or s["processes"][0]["exit_code"] != 0:
            problems.append(f"not-ready summary: {s}")
        bad = tmp / "bad.yaml"
        bad.write_text(yaml.safe_dump({"processes": [dict(planner, restrat="never")]}))
        r = subprocess.run([cooperrisk, "launch", str(bad)], capture_output=True, text=True, timeout=30)
        if r.returncode != 2 or "did you mean 'restart'" not in r.stderr or "started" in r.stderr:
            problems.append(f"bad file: exit {r.returncode}, expected 2 naming the key: {r.stderr!r}")
    else:
        sys.exit(f"unknown mode {mode}")
    print(f"{mode}: {time.monotonic() - t_start:.1f} s wall")

if problems:
    print("\n".join(problems))
    sys.exit(1)
print(f"cooperrisk launch {mode}: ok")
