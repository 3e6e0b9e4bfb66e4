"""Shared by the system tests that run the pipeline as separate processes in lock-step:
starting the agents and nodes, running the world, and collecting each process's JSON
summary (the last line it prints)."""
import json
import pathlib
import subprocess


def start(cmd):
    """Starts one node process; its stdout/stderr are collected by collect()."""
    return subprocess.Popen([str(c) for c in cmd], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)


def start_agents(agent_exe, scenario, agents, domain, ticks, tmp: pathlib.Path, link):
    """One cooperrisk-agent per (name, bus) in `agents`, detector error model, `link` as a
    YAML flow mapping; returns {name: Popen}."""
    procs = {}
    for name, bus in agents.items():
        config = tmp / f"{name}.yaml"
        config.write_text(f"agent_id: {name}\nscenario: {scenario}\ndetector: model\nlink: {link}\n")
        procs[name] = start([agent_exe, "--config", config, "--bus", bus, "--loopback", "--domain", domain,
                             "--ticks", ticks, "--timeout", "120"])
    return procs


def run_world(world_exe, scenario, domain, duration_s, lock_step, extra=()):
    """The world on Cyclone, in lock-step with the named nodes (plus `extra` flags, e.g.
    --closed-loop); returns the CompletedProcess."""
    return subprocess.run([str(world_exe), "--scenario", str(scenario), "--bus", "cyclone", "--loopback",
                           "--domain", str(domain), "--duration", str(duration_s),
                           "--lock-step", ",".join(lock_step), "--lock-step-timeout", "60",
                           *[str(e) for e in extra]],
                          capture_output=True, text=True, timeout=180)


def collect(procs, problems):
    """Waits for every process; returns {name: JSON summary} and appends failures to
    `problems`."""
    results = {}
    for name, p in procs.items():
        out, err = p.communicate(timeout=150)
        if p.returncode != 0 or not out.strip():
            problems.append(f"{name}: exit {p.returncode}: {err}")
            continue
        results[name] = json.loads(out.strip().splitlines()[-1])
    return results
