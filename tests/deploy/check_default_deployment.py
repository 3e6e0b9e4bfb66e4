#!/usr/bin/env python3
"""Deployment test: the default deployment's configs (deploy/deployments/default) run
together as separate processes on one host in wall time, with the one-host DDS profile and
mixed vendors as in compose.yaml (vehicles and their planners on Cyclone, roadside, fusion,
risk and world on Fast DDS): 9 roles start and report ready, the world runs 5 s of the
scenario at real time, every planner publishes risk-aware plans over risk maps of its ego,
the recorder holds every stage's topic, and SIGTERM ends every role with exit 0 and the
recording closed cleanly. (The recorder writes to a temporary file instead of the
container volume path of recorder.yaml.) Thresholds are loose on purpose: on a loaded
2-core machine the PCL agents skip ticks; the lock-step tests pin exact counts."""
import contextlib
import pathlib
import signal
import sqlite3
import sys
import tempfile

import yaml

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "system"))
from role_process import Role  # noqa: E402

deploy = pathlib.Path(sys.argv[1]).resolve()
exe = {pathlib.Path(p).name: p for p in sys.argv[2:]}
default = deploy / "deployments" / "default"
profile = deploy / "dds" / "one_host.yaml"
compose = yaml.safe_load((deploy / "docker" / "compose.yaml").read_text())["services"]
DOMAIN = "216"
DURATION_S = "5"
problems = []


def option(command, name):
    return command[command.index(name) + 1]


with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    db = tmp / "default.db"
    recorder_config = yaml.safe_load((default / "recorder.yaml").read_text())
    recorder_config["output"] = str(db)
    (tmp / "recorder.yaml").write_text(yaml.safe_dump(recorder_config))
    roles, world_cmd = {}, None
    for name, svc in compose.items():  # the services as compose runs them, the profile swapped
        cmd = [str(c) for c in svc["command"]]
        config = default / pathlib.PurePosixPath(option(cmd, "--config")).name
        if cmd[0] == "cooperrisk-recorder":
            config = tmp / "recorder.yaml"
        args = [exe[cmd[0]], "--config", config, "--bus", option(cmd, "--bus"), "--dds", profile,
                "--domain", DOMAIN]
        if cmd[0] == "cooperrisk-world":
            world_cmd = args + ["--duration", DURATION_S]
        else:
            roles[name] = Role(args)
    for name, r in roles.items():
        if not r.wait_ready(60):
            problems.append(f"{name}: not ready: {r.stderr!r}")
    if not problems:
        w = Role(world_cmd)
        code = w.wait(120)
        if code != 0:
            problems.append(f"world: exit {code}: {w.stderr!r}")
    for name, r in roles.items():
        code = r.stop(signal.SIGTERM, 20)
        if code != 0:
            problems.append(f"{name}: SIGTERM -> exit {code}: {r.stderr[-2000:]!r}")
    if db.exists():
        with contextlib.closing(sqlite3.connect(db)) as c:
            meta = dict(c.execute("SELECT key, value FROM run_metadata"))
            topics = dict(c.execute("SELECT topic, COUNT(*) FROM messages GROUP BY topic"))
            plans = dict(c.execute("SELECT ego_id, COUNT(*) FROM plan WHERE status = 0 GROUP BY ego_id"))
            maps = dict(c.execute("SELECT ego_id, COUNT(*) FROM risk_map GROUP BY ego_id"))
        if meta.get("closed_cleanly") != "1":
            problems.append(f"recorder: recording not closed cleanly: {meta}")
        for topic in ("v2x/clock", "v2x/ground_truth", "v2x/detections", "v2x/fused_objects",
                      "v2x/predictions", "v2x/risk_map", "v2x/plan", "v2x/status"):
            if topics.get(topic, 0) == 0:
                problems.append(f"recording: nothing on {topic}: {topics}")
        for ego in ("cav1", "cav2"):
            if plans.get(ego, 0) < 5 or maps.get(ego, 0) < 5:
                problems.append(f"{ego}: {plans.get(ego, 0)} ok plans over {maps.get(ego, 0)} risk maps, expected >= 5")
        print(f"default deployment, {DURATION_S} s wall time: {sum(topics.values())} messages recorded, "
              f"ok plans {plans}, risk maps {maps}")
    else:
        problems.append("recorder: no recording")

if problems:
    print("\n".join(problems))
    sys.exit(1)
print("default deployment on one host (Fast DDS + Cyclone, wall time): ok")
