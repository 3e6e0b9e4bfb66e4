#!/usr/bin/env python3
"""Network-fault test on the multi-host rig: the default experiment's nodes, one network
namespace each (deploy/netns/rig.sh, `cooperrisk deploy --netns --wall-time`), at 10 Hz
on the system clock. Once the fusion server takes all 4 agents, the link of rsu1's
namespace is cut (its veth in the root namespace set down): fusion leaves rsu1 out once it
has been silent for agent_timeout_s (1 s) and runs on with the other 3; when the link
returns it takes rsu1 back (its gate counts a resume). No process fails: the launcher ends
the run and exits 0. Every wait is a condition with a deadline, read from the live
recording (fusion's `shared.agents_active` counter on v2x/status). Skipped (exit 77) with
the reason where network namespaces cannot be created. Under COOPERRISK_TEST_SLOWDOWN
(tests/system/slowdown.py) the world runs slower and the waits are longer by the factor."""
import contextlib
import pathlib
import sqlite3
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "system"))
from slowdown import REAL_TIME_FACTOR, announce, wall  # noqa: E402

cli, deploy, domain = sys.argv[1], pathlib.Path(sys.argv[2]).resolve(), sys.argv[3]
rig = deploy / "netns" / "rig.sh"
problems = []

check = subprocess.run([rig, "check"], capture_output=True, text=True)
if check.returncode != 0:
    print(f"SKIP: {check.stderr.strip()}")
    sys.exit(77)


def fusion_counter(db, name):
    """(stamp_ns, value) of a fusion Status counter, in the order recorded so far."""
    try:
        with contextlib.closing(sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=2)) as c:
            return c.execute("SELECT s.stamp_ns, k.value FROM status s JOIN counter k ON k.parent_id = s.id "
                             "WHERE s.node_name = 'fusion' AND k.name = ? ORDER BY s.id", (name,)).fetchall()
    except sqlite3.Error:
        return []  # not created or not committed yet


def wait_for(what, condition, deadline_s):
    end = time.monotonic() + deadline_s
    while time.monotonic() < end:
        if launcher.poll() is not None:
            return False
        if condition():
            return True
        time.sleep(0.1)  # polling interval of a condition with a deadline
    problems.append(f"not within {deadline_s:g} s: {what}")
    return False


def active_now(db):
    rows = fusion_counter(db, "shared.agents_active")
    return rows[-1][1] if rows else None


announce()
with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    config = tmp / "fault.yaml"
    config.write_text("name: link_fault\nduration_s: 30\nperception: v2x\npredictor: map\n")
    out = tmp / "rig"
    d = subprocess.run([cli, "deploy", config, "--output", out, "--vendors", "cyclone", "--netns",
                        "--wall-time", "--real-time-factor", str(REAL_TIME_FACTOR), "--domain", domain], capture_output=True, text=True, timeout=120)
    if d.returncode != 0:
        sys.exit(f"deploy: exit {d.returncode}: {d.stderr}")
    plan = [line.split() for line in (out / "netns.tsv").read_text().splitlines()
            if line and not line.startswith("#")]
    bridge = plan[0][1]
    names = [ns for kind, ns, _ in plan if kind == "ns"]
    veth = f"{bridge}v{names.index('cr-rsu1')}"
    db = out / "recording.db"
    subprocess.run([rig, "up", out / "netns.tsv"], check=True, capture_output=True, timeout=120)
    log = open(tmp / "launch.log", "w")
    launcher = subprocess.Popen([cli, "launch", out / "deployment.yaml"], stdout=log, stderr=subprocess.STDOUT)
    try:
        if wait_for("fusion takes all 4 agents", lambda: active_now(db) == 4, wall(120)):
            subprocess.run(["ip", "link", "set", veth, "down"], check=True)
            cut = time.monotonic()
            if wait_for("fusion leaves rsu1 out after the cut", lambda: active_now(db) == 3, wall(15)):
                dropped_after = time.monotonic() - cut
                subprocess.run(["ip", "link", "set", veth, "up"], check=True)
                restored = time.monotonic()
                if wait_for("fusion takes rsu1 back", lambda: active_now(db) == 4, wall(20)):
                    back_after = time.monotonic() - restored
                    print(f"rsu1 cut: left out after {dropped_after:.2f} s, taken back "
                          f"{back_after:.2f} s after the link returned")
                    if dropped_after < 0.9:
                        problems.append(f"rsu1 left out {dropped_after:.2f} s after the cut, "
                                        "before its agent_timeout_s of 1 s")
        code = launcher.wait(timeout=wall(180))
        if code != 0:
            problems.append(f"launcher exit {code} (a process failed)")
        resumes = fusion_counter(db, "shared.rsu1.resumes")
        if not resumes or resumes[-1][1] < 1:
            problems.append(f"fusion counted no resume of rsu1: {resumes[-1:] if resumes else 'none'}")
    finally:
        if launcher.poll() is None:
            launcher.kill()
        subprocess.run([rig, "down", out / "netns.tsv"], capture_output=True, timeout=120)
        log.close()
    if problems:
        print("\n".join((tmp / "launch.log").read_text().splitlines()[-30:]))

for p in problems:
    print("FAIL:", p)
sys.exit(1 if problems else 0)
