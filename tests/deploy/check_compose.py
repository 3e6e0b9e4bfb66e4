#!/usr/bin/env python3
"""Deployment test: deploy/docker (no Docker engine runs here, so everything short of
running the containers).
  compose.yaml: one service per process of the default deployment (2 CAV agents, 2 roadside
    agents, fusion, risk, 2 planners, world, recorder); each command names a role executable
    the build produces and the image installs, a config under deploy/ that exists and that
    the real executable accepts (--check-config, with the DDS profile the service uses), the
    container DDS profile; configs mounted read-only; every service on the user-defined
    bridge network; the recording on a named volume at the recorder's output directory.
  Dockerfile: a build stage and a final stage on Debian bookworm; the final stage runs as a
    non-root user, installs no -dev package, compiler or JRE, and installs every Debian
    package that provides a shared library the executables load (their ELF NEEDED entries,
    mapped with dpkg -S on this machine, which builds on the same Debian release).
  Dockerfile.dockerignore and /.dockerignore are identical and keep build trees out.
  `docker compose config` / `docker-compose config` validate the file when installed."""
import pathlib
import re
import shutil
import subprocess
import sys

import yaml

deploy = pathlib.Path(sys.argv[1]).resolve()
repo = deploy.parent
executables = {pathlib.Path(p).name: pathlib.Path(p) for p in sys.argv[2:]}
docker_dir = deploy / "docker"
IMAGE_DEPLOY = pathlib.PurePosixPath("/opt/cooperrisk/deploy")
problems = []

compose = yaml.safe_load((docker_dir / "compose.yaml").read_text())
services = compose["services"]


def host_path(image_path):
    """The repository file a path inside the image stands for (deploy/ is copied whole)."""
    rel = pathlib.PurePosixPath(image_path).relative_to(IMAGE_DEPLOY)
    return deploy / rel


def option(command, name):
    return command[command.index(name) + 1] if name in command else None


# --- compose.yaml -------------------------------------------------------------------
roles = {}
for name, svc in services.items():
    cmd = [str(c) for c in svc.get("command", [])]
    if not cmd:
        problems.append(f"{name}: no command")
        continue
    exe = cmd[0]
    if exe not in executables:
        problems.append(f"{name}: command {exe!r} is not one of the built role executables {sorted(executables)}")
        continue
    config, dds, bus = option(cmd, "--config"), option(cmd, "--dds"), option(cmd, "--bus")
    if config is None or dds is None or bus not in ("fastdds", "cyclone"):
        problems.append(f"{name}: command must give --config, --dds and --bus fastdds|cyclone: {cmd}")
        continue
    if pathlib.PurePosixPath(dds).name != "container.yaml":
        problems.append(f"{name}: --dds {dds}, expected the container profile (deploy/dds/container.yaml)")
    config_file, dds_file = host_path(config), host_path(dds)
    missing = [f for f in (config_file, dds_file) if not f.is_file()]
    for f in missing:
        problems.append(f"{name}: {f} does not exist")
    if missing:
        continue
    # The mount that serves the config must be read-only and come from the same folder.
    mounts = [v for v in svc.get("volumes", []) if isinstance(v, dict) and v.get("type") == "bind"]
    for image_file in (config, dds):
        covering = [m for m in mounts if image_file.startswith(m["target"].rstrip("/") + "/")]
        if not covering:
            problems.append(f"{name}: {image_file} is not served by a bind mount")
        for m in covering:
            src = (docker_dir / m["source"]).resolve()
            if not m.get("read_only"):
                problems.append(f"{name}: mount {m['source']} -> {m['target']} is not read-only")
            if src != host_path(m["target"]):
                problems.append(f"{name}: mount {m['source']} does not match the image path {m['target']}")
    if "network_mode" in svc or svc.get("networks") != ["v2x"]:
        problems.append(f"{name}: expected networks [v2x] and no network_mode, got {svc.get('networks')}")
    if svc.get("build", {}).get("dockerfile") != "deploy/docker/Dockerfile":
        problems.append(f"{name}: not built from deploy/docker/Dockerfile")
    # The real executable accepts the config and the profile, as the container would run it.
    p = subprocess.run([executables[exe], "--config", config_file, "--dds", dds_file, "--bus", bus,
                        "--check-config"], capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        problems.append(f"{name}: {exe} --check-config rejects {config_file.name}: exit {p.returncode}: "
                        f"{p.stderr.strip()}")
    roles[name] = (exe, yaml.safe_load(config_file.read_text()))

kinds = sorted(exe for exe, _ in roles.values())
expected = sorted(["cooperrisk-agent"] * 4 + ["cooperrisk-fusion", "cooperrisk-risk"] +
                  ["cooperrisk-planner"] * 2 + ["cooperrisk-world", "cooperrisk-recorder"])
if kinds != expected:
    problems.append(f"services run {kinds}, expected the default deployment {expected}")
agents = sorted(c["agent_id"] for exe, c in roles.values() if exe == "cooperrisk-agent")
if agents != ["cav1", "cav2", "rsu1", "rsu2"]:
    problems.append(f"agents {agents}, expected 2 CAVs and 2 roadside units")
egos = sorted(c["ego_id"] for exe, c in roles.values() if exe == "cooperrisk-planner")
if egos != ["cav1", "cav2"]:
    problems.append(f"planners for {egos}, expected one per CAV")
if compose.get("networks", {}).get("v2x", {}).get("driver") != "bridge":
    problems.append("network v2x must be a user-defined bridge")
rec = [(n, c) for n, (exe, c) in roles.items() if exe == "cooperrisk-recorder"]
if rec:
    rec_name, rec_config = rec[0]
    out_dir = str(pathlib.PurePosixPath(rec_config["output"]).parent)
    vols = [v for v in services[rec_name]["volumes"] if isinstance(v, dict) and v.get("type") == "volume"]
    if not any(v["target"] == out_dir and v["source"] in compose.get("volumes", {}) for v in vols):
        problems.append(f"recorder: its output directory {out_dir} is not a named volume")
    if services[rec_name].get("restart") != "no":
        problems.append("recorder: must not be restarted (it would refuse to replace its recording)")

# --- Dockerfile -----------------------------------------------------------------------
lines, buf = [], ""
for raw in (docker_dir / "Dockerfile").read_text().splitlines():
    if raw.lstrip().startswith("#") and not buf:
        continue
    buf += raw.rstrip("\\").strip() + " "
    if not raw.rstrip().endswith("\\"):
        lines.append(buf.strip())
        buf = ""
lines = [line for line in lines if line]
stages = []  # (FROM line, [instructions])
for line in lines:
    if line.upper().startswith("FROM "):
        stages.append((line, []))
    elif stages:
        stages[-1][1].append(line)
if len(stages) < 2:
    problems.append(f"Dockerfile: {len(stages)} stage(s), expected a build and a final stage")
else:
    args = dict(re.findall(r"^ARG (\w+)=(\S+)", "\n".join(lines), re.M))
    for from_line, _ in stages:
        image = re.sub(r"\$\{(\w+)\}", lambda m: args.get(m.group(1), ""), from_line.split()[1])
        if not image.startswith("debian:bookworm"):
            problems.append(f"Dockerfile: {from_line}: expected a Debian bookworm image, got {image}")
    final = stages[-1][1]
    users = [i.split()[1] for i in final if i.upper().startswith("USER ")]
    if not users or users[-1].split(":")[0] in ("root", "0"):
        problems.append(f"Dockerfile: the final stage must end as a non-root USER, got {users}")
    installs = " ".join(i for i in final if i.upper().startswith("RUN ") and "apt-get install" in i)
    pkgs = set(re.findall(r"\b(lib[\w.+-]+|g\+\+|gcc|cmake|ninja-build|fastddsgen|default-jre[\w-]*|"
                          r"openjdk[\w-]*|git)\b", installs))
    build_only = {p for p in pkgs if p.endswith("-dev") or p in ("g++", "gcc", "cmake", "ninja-build",
                                                                     "fastddsgen", "git")
                  or p.startswith(("default-jre", "openjdk"))}
    if build_only:
        problems.append(f"Dockerfile: the final stage installs build-only packages {sorted(build_only)}")
    copied = " ".join(i for i in final if i.upper().startswith("COPY "))
    if "--from=build" not in copied:
        problems.append("Dockerfile: the final stage copies nothing from the build stage")
    build_steps = " ".join(stages[0][1])
    for exe in set(kinds):
        # The build stage copies each executable from where CMake puts it: the same path
        # below the build tree as in this test's build tree (found by its CMakeCache.txt).
        exe_path = executables[exe].resolve()
        root = next((d for d in exe_path.parents if (d / "CMakeCache.txt").is_file()), None)
        in_tree = f"build/{exe_path.relative_to(root)}" if root else exe
        if f"--target {exe}" not in build_steps and f" {exe} " not in build_steps:
            problems.append(f"Dockerfile: the build stage does not build {exe}")
        if in_tree not in build_steps:
            problems.append(f"Dockerfile: the build stage does not copy {in_tree}")
    # Every shared library the executables load comes from a package the final stage installs
    # (or from the base image: libc6, libgcc-s1, libstdc++6 are in bookworm-slim).
    base = {"libc6", "libgcc-s1", "libstdc++6"}
    needed = set()
    for exe in set(kinds):
        out = subprocess.run(["readelf", "-d", executables[exe]], capture_output=True, text=True).stdout
        needed |= set(re.findall(r"\(NEEDED\)\s+Shared library: \[(.+?)\]", out))
    # The image builds with CMAKE_BUILD_TYPE=Release. A sanitizer build (the asan preset)
    # needs other libraries: its runtime, and 69 more (measured: PCL's visualisation
    # stack with Qt, X11 and GLEW, Boost) that the release build's --as-needed link
    # leaves out. Its NEEDED set says nothing about the image's.
    if any(re.match(r"lib(asan|ubsan|tsan|lsan)\.so", lib) for lib in needed):
        print("Dockerfile: library check skipped, the executables are a sanitizer build")
        needed = set()
    ldd = {}
    for exe in set(kinds):
        for m in re.finditer(r"^\s*(\S+) => (\S+)", subprocess.run(["ldd", executables[exe]], capture_output=True,
                                                                      text=True).stdout, re.M):
            ldd[m.group(1)] = m.group(2)
    for lib in sorted(needed):
        if lib.startswith("ld-linux"):
            continue  # the dynamic loader: libc6
        path = ldd.get(lib)
        if path is None or path == "not":
            problems.append(f"{lib}: not found by ldd")
            continue
        pkg = None
        # dpkg knows a file by the path its package ships it at: /lib or /usr/lib (merged /usr).
        resolved = str(pathlib.Path(path).resolve())
        for candidate in dict.fromkeys([path, resolved, resolved.replace("/usr/lib/", "/lib/", 1),
                                        path.replace("/lib/", "/usr/lib/", 1)]):
            owner = subprocess.run(["dpkg", "-S", candidate], capture_output=True, text=True)
            if owner.returncode == 0:
                pkg = owner.stdout.split(":")[0].strip()
                break
        if pkg is None:
            problems.append(f"{lib} ({path}): no Debian package owns it")
        elif pkg not in pkgs and pkg not in base:
            problems.append(f"Dockerfile: the final stage lacks {pkg} (provides {lib})")
    print(f"Dockerfile: {len(stages)} stages, final as USER {users[-1] if users else '?'}, "
          f"{len(pkgs)} runtime packages cover {len(needed)} NEEDED libraries")

ignore = (docker_dir / "Dockerfile.dockerignore").read_text()
if not (repo / ".dockerignore").is_file() or (repo / ".dockerignore").read_text() != ignore:
    problems.append("/.dockerignore must be identical to deploy/docker/Dockerfile.dockerignore")
for entry in (".git", "build/"):
    if entry not in ignore.split():
        problems.append(f"Dockerfile.dockerignore: {entry} is not ignored")

# --- the docker client, if it can validate offline --------------------------------------
validated = False
for tool in (["docker", "compose"], ["docker-compose"]):
    if shutil.which(tool[0]) is None:
        continue
    probe = subprocess.run([*tool, "version"], capture_output=True, text=True, timeout=60)
    if probe.returncode != 0:
        first = (probe.stderr or probe.stdout).strip().splitlines()
        print(f"{' '.join(tool)}: not available here ({first[0] if first else 'exit ' + str(probe.returncode)})")
        continue
    p = subprocess.run([*tool, "-f", docker_dir / "compose.yaml", "config", "--quiet"], capture_output=True,
                       text=True, timeout=60)
    if p.returncode == 0:
        print(f"{' '.join(tool)} config: compose.yaml is valid")
        validated = True
        break
    problems.append(f"{' '.join(tool)} config: exit {p.returncode}: {p.stderr.strip()}")
    validated = True
    break
if not validated:
    print("compose.yaml: no compose implementation here to validate it (checked by this test's own rules)")

print(f"compose.yaml: {len(services)} services: " + ", ".join(f"{n}={roles[n][0]}" for n in roles))
if problems:
    print("\n".join(problems))
    sys.exit(1)
print("deploy/docker: compose services, configs, Dockerfile stages and runtime packages: ok")
