#!/usr/bin/env bash
# The multi-host rig on one machine: one Linux network namespace per process of a
# deployment, each with its loopback up and a veth pair to one bridge in the root
# namespace, addressed on the project's test network (10.77.0.0/24). DDS then runs as
# between hosts: unicast peers, multicast off (the profiles `cooperrisk deploy --netns`
# writes). Needs root (CAP_NET_ADMIN) and iproute2.
#
#   deploy/netns/rig.sh up   PLAN        create the bridge and the namespaces
#   deploy/netns/rig.sh down PLAN        remove them (no error for what is not there)
#   deploy/netns/rig.sh run  PLAN -- CMD [ARGS...]
#                                        up, run CMD in the root namespace (e.g.
#                                        `cooperrisk launch DIR/deployment.yaml`), then
#                                        down, even when CMD fails or is interrupted;
#                                        exits with CMD's exit code
#   deploy/netns/rig.sh check            exit 0 if namespaces can be created here, else
#                                        print why and exit 77
#
# PLAN is the netns.tsv that `cooperrisk deploy --netns` writes, one line per item:
#   bridge NAME ADDRESS/PREFIX          the bridge, with the launcher's address
#   ns NAMESPACE ADDRESS/PREFIX         one namespace per process
# Lines starting with '#' are comments. docs/deployment.md ("Multi-host rig") has more.
set -euo pipefail

die() { echo "rig.sh: $*" >&2; exit 2; }

read_plan() {
  local plan=$1
  [ -f "$plan" ] || die "$plan: no such plan file (cooperrisk deploy --netns writes netns.tsv)"
  BRIDGE="" BRIDGE_ADDR=""
  NAMESPACES=() ADDRESSES=()
  local kind name addr line=0
  while read -r kind name addr; do
    line=$((line + 1))
    case "$kind" in
      ''|'#'*) continue ;;
      bridge) BRIDGE=$name BRIDGE_ADDR=$addr ;;
      ns) NAMESPACES+=("$name") ADDRESSES+=("$addr") ;;
      *) die "$plan:$line: '$kind': expected 'bridge' or 'ns'" ;;
    esac
    if [ -z "$name" ] || [ -z "$addr" ]; then die "$plan:$line: expected KIND NAME ADDRESS/PREFIX"; fi
  done < "$plan"
  [ -n "$BRIDGE" ] || die "$plan: no 'bridge' line"
  [ ${#NAMESPACES[@]} -gt 0 ] || die "$plan: no 'ns' line"
}

# Veth names are limited to 15 characters: the root side is <bridge>v<index>.
veth_of() { echo "${BRIDGE}v$1"; }

down() {
  local i
  for i in "${!NAMESPACES[@]}"; do
    ip netns pids "${NAMESPACES[$i]}" 2>/dev/null | xargs -r kill -KILL 2>/dev/null || true
    ip link del "$(veth_of "$i")" 2>/dev/null || true
    ip netns del "${NAMESPACES[$i]}" 2>/dev/null || true
  done
  ip link del "$BRIDGE" 2>/dev/null || true
}

up() {
  down  # a rig left over by a killed run
  ip link add "$BRIDGE" type bridge
  ip addr add "$BRIDGE_ADDR" dev "$BRIDGE"
  ip link set "$BRIDGE" up
  local i ns veth
  for i in "${!NAMESPACES[@]}"; do
    ns=${NAMESPACES[$i]} veth=$(veth_of "$i")
    ip netns add "$ns"
    ip -n "$ns" link set lo up
    ip link add "$veth" type veth peer name eth0 netns "$ns"
    ip link set "$veth" master "$BRIDGE" up
    ip -n "$ns" addr add "${ADDRESSES[$i]}" dev eth0
    ip -n "$ns" link set eth0 up
  done
  echo "rig.sh: bridge $BRIDGE ($BRIDGE_ADDR) and ${#NAMESPACES[@]} namespaces up" >&2
}

check() {
  if [ "$(id -u)" -ne 0 ]; then echo "rig.sh: network namespaces need root" >&2; exit 77; fi
  command -v ip >/dev/null || { echo "rig.sh: the ip command (iproute2) is missing" >&2; exit 77; }
  local probe="cooperrisk-probe-$$"
  if ! err=$(ip netns add "$probe" 2>&1); then
    echo "rig.sh: cannot create a network namespace here: $err" >&2; exit 77
  fi
  if ! err=$(ip link add "${probe:0:10}b" type bridge 2>&1); then
    ip netns del "$probe"; echo "rig.sh: cannot create a bridge here: $err" >&2; exit 77
  fi
  ip link del "${probe:0:10}b"; ip netns del "$probe"
}

cmd=${1:-}
case "$cmd" in
  check) check ;;
  up) [ $# -eq 2 ] || die "usage: rig.sh up PLAN"; read_plan "$2"; up ;;
  down) [ $# -eq 2 ] || die "usage: rig.sh down PLAN"; read_plan "$2"; down ;;
  run)
    [ $# -ge 4 ] && [ "$3" = "--" ] || die "usage: rig.sh run PLAN -- CMD [ARGS...]"
    read_plan "$2"; shift 3
    trap down EXIT
    trap 'exit 130' INT
    trap 'exit 143' TERM
    up
    set +e
    "$@"
    code=$?
    set -e
    exit $code
    ;;
  *) die "usage: rig.sh up|down|run|check ... (see the header of this file)" ;;
esac
