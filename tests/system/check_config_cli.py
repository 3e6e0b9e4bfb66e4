#!/usr/bin/env python3
"""System test: `cooperrisk config defaults SECTION` prints reference YAML that
`cooperrisk config check SECTION FILE` accepts; a bad file fails with exit code 2
and a message naming the file, the key path, the line and the expectation."""
import pathlib
import subprocess
import sys
import tempfile

exe = sys.argv[1]
problems = []


def run(*args):
    return subprocess.run([exe, *args], capture_output=True, text=True, timeout=60)


with tempfile.TemporaryDirectory() as tmp:
    for section in ("bus", "dds", "logging"):
        ref = run("config", "defaults", section)
        if ref.returncode != 0 or not ref.stdout.strip():
            problems.append(f"defaults {section}: exit {ref.returncode}, {ref.stderr}")
            continue
        path = pathlib.Path(tmp) / f"{section}.yaml"
        path.write_text(ref.stdout)
        check = run("config", "check", section, str(path))
        if check.returncode != 0:
            problems.append(f"check of the reference {section} config failed: {check.stderr}")

    bad = pathlib.Path(tmp) / "bad_bus.yaml"
    bad.write_text("kind: cyclone\ndds:\n  domian_id: 3\n")
    check = run("config", "check", "bus", str(bad))
    for part in ("bad_bus.yaml:3", "domian_id", "did you mean 'domain_id'"):
        if part not in check.stderr:
            problems.append(f"unknown-key error lacks {part!r}: {check.stderr!r}")
    if check.returncode != 2:
        problems.append(f"unknown key: exit code {check.returncode}, expected 2")

    bad.write_text("kind: zeromq\n")
    check = run("config", "check", "bus", str(bad))
    if check.returncode != 2 or "inproc, fastdds, cyclone" not in check.stderr:
        problems.append(f"bad enum: exit {check.returncode}, {check.stderr!r}")

    bad.write_text("dds:\n  socket_buffer_bytes: -5\n")
    check = run("config", "check", "bus", str(bad))
    if check.returncode != 2 or "dds.socket_buffer_bytes" not in check.stderr:
        problems.append(f"negative size: exit {check.returncode}, {check.stderr!r}")

    missing = run("config", "check", "bus", str(pathlib.Path(tmp) / "nope.yaml"))
    if missing.returncode != 2 or "nope.yaml" not in missing.stderr:
        problems.append(f"missing file: exit {missing.returncode}, {missing.stderr!r}")

    usage = run("config", "defaults", "nosuchsection")
    if usage.returncode == 0:
        problems.append("an unknown section was accepted")

for p in problems:
    print("FAIL:", p)
sys.exit(1 if problems else 0)
