#!/usr/bin/env python3
"""System test: `cooperrisk train` hands its arguments to cooperrisk-train when the build
has it (libtorch found), and otherwise says exactly what is missing (exit 2)."""
import subprocess
import sys

cli, trainer_built = sys.argv[1], sys.argv[2] == "1"
problems = []
r = subprocess.run([cli, "train", "--help"], capture_output=True, text=True, timeout=60)
if trainer_built:
    if r.returncode != 0 or "--train-suite" not in r.stdout:
        problems.append(f"train --help: exit {r.returncode}: {r.stdout[:300]} {r.stderr[:300]}")
    # The trainer's own argument check answers (its required options first).
    bad = subprocess.run([cli, "train", "--no-such-option"], capture_output=True, text=True, timeout=60)
    if bad.returncode == 0 or "is required" not in bad.stdout + bad.stderr:
        problems.append(f"train --no-such-option: exit {bad.returncode}: {bad.stderr[:300]}")
else:
    if r.returncode != 2 or "libtorch-dev" not in r.stderr or "cooperrisk-train" not in r.stderr:
        problems.append(f"train without the trainer: exit {r.returncode}: {r.stderr!r}")
top = subprocess.run([cli, "--help"], capture_output=True, text=True, timeout=60)
if "train" not in top.stdout:
    problems.append("cooperrisk --help does not list train")
for p in problems:
    print("FAIL:", p)
print("trainer built" if trainer_built else "trainer not built", "- ok" if not problems else "")
sys.exit(1 if problems else 0)
