# syntax=docker/dockerfile:1
# CooperRisk role executables in one image (docs/deployment.md). Build from the
# repository root:
#   docker build -f deploy/docker/Dockerfile -t cooperrisk:0.1.0 .
# or let `docker compose -f deploy/docker/compose.yaml build` do it.
#
# Stage "build": Debian bookworm with the build packages of scripts/install-deps.sh
# (--build-only: no test, benchmark or training packages), a Release build of the six
# role executables with tests and benchmarks off.
# Stage "runtime": bookworm-slim with only the shared libraries those executables load
# (their ELF NEEDED entries, mapped to Debian packages; tests/deploy/check_compose.py
# recomputes that list from the build and checks it against this file), the
# executables, deploy/ (configs, DDS profiles, scenarios, models), a non-root user.

ARG DEBIAN_RELEASE=bookworm

FROM debian:${DEBIAN_RELEASE} AS build
ENV DEBIAN_FRONTEND=noninteractive
# The source lives at the path the runtime image keeps for deploy/: the risk service
# finds its predictor weights at the deploy/models path compiled into it.
WORKDIR /opt/cooperrisk
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN ./scripts/install-deps.sh --build-only && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCOOPERRISK_BUILD_TESTS=OFF -DCOOPERRISK_BUILD_BENCHMARKS=OFF \
 && cmake --build build --target cooperrisk-agent cooperrisk-fusion cooperrisk-risk \
      cooperrisk-planner cooperrisk-world cooperrisk-recorder \
 && mkdir -p /opt/cooperrisk/bin \
 && cp build/agents/node/cooperrisk-agent build/fusion_server/node/cooperrisk-fusion \
      build/risk_service/node/cooperrisk-risk build/planner/node/cooperrisk-planner \
      build/sim/world/cooperrisk-world build/eval/recorder/cooperrisk-recorder /opt/cooperrisk/bin/ \
 && strip --strip-debug /opt/cooperrisk/bin/*

FROM debian:${DEBIAN_RELEASE}-slim AS runtime
ENV DEBIAN_FRONTEND=noninteractive
# Runtime shared libraries only (no -dev package, no compiler, no JRE).
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libddsc0debian libfastrtps2.9 libfastcdr1 \
      libpcl-common1.13 libpcl-filters1.13 libpcl-io1.13 libpcl-segmentation1.13 \
      libyaml-cpp0.7 libsqlite3-0 libtinyxml2-9 libspdlog1.10 libfmt9 \
 && rm -rf /var/lib/apt/lists/*
# A fixed uid/gid so a bind-mounted recordings directory can be prepared on the host.
RUN groupadd --system --gid 10001 cooperrisk \
 && useradd --system --uid 10001 --gid cooperrisk --home-dir /var/lib/cooperrisk \
      --shell /usr/sbin/nologin cooperrisk \
 && mkdir -p /var/lib/cooperrisk/recordings \
 && chown -R cooperrisk:cooperrisk /var/lib/cooperrisk
COPY --from=build /opt/cooperrisk/bin/ /usr/local/bin/
COPY --from=build /opt/cooperrisk/deploy/ /opt/cooperrisk/deploy/
USER cooperrisk:cooperrisk
WORKDIR /var/lib/cooperrisk
VOLUME ["/var/lib/cooperrisk/recordings"]
# The role executables end on SIGTERM by deleting their DDS entities (and the recorder
# by closing its recording), then exit 0.
STOPSIGNAL SIGTERM
CMD ["cooperrisk-world", "--help"]
