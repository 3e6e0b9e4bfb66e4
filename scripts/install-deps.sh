#!/usr/bin/env bash
# Installs every Debian 12 package the project needs to build, test and run.
# Idempotent: when everything is present it only runs dpkg-query and exits.
# --build-only: only what building the executables needs (the container image's build
# stage, deploy/docker/Dockerfile, configured with tests and benchmarks off).
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config git ca-certificates python3
  # DDS: Fast DDS (+ fastddsgen, a Java program) and Cyclone DDS
  libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless
  cyclonedds-dev cyclonedds-tools
  # algorithms, config, logging, storage
  libeigen3-dev libpcl-dev libspdlog-dev libfmt-dev libyaml-cpp-dev libcli11-dev
  nlohmann-json3-dev libsqlite3-dev libpng-dev libtinyxml2-dev zlib1g-dev
)
if [ "${1:-}" != "--build-only" ]; then
  packages+=(
    # tests and benchmarks
    libgtest-dev libgmock-dev libbenchmark-dev
    # deployment tests (tests/deploy): compose.yaml parsed with PyYAML and validated
    # offline by docker-compose 1.29 (`config`; no Docker engine needed)
    python3-yaml docker-compose
    # the multi-host rig (deploy/netns/rig.sh): network namespaces, veth, bridges
    iproute2
    # the DDS Security test PKI (deploy/security/make_pki.sh, bus_security_test)
    openssl
    # training of the learned predictors (cooperrisk-train, tools/train; optional at build
    # time: without it the trainer and the libtorch parity tests are skipped)
    libtorch-dev
  )
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = "installed" ] || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
