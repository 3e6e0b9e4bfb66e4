#!/usr/bin/env bash
# Runs every libFuzzer target of the `fuzz` preset on seeds made from the repository's own
# files (a scenario, the CommonRoad recording, the shipped weights, ...) and prints one
# line per target: executions, coverage (libFuzzer's cov/ft), corpus size, time, and
# whether it found anything. Crashes, leaks and timeouts leave their input in
# build/fuzz/findings/<target>/ and make the script exit 1.
#
#   tests/fuzz/run_fuzzers.sh [RUNS] [TARGET...]     RUNS defaults to 1000000; each target
#                                                    stops after RUNS or 10 minutes
#   FUZZ_WORK=DIR puts corpora, logs and findings there (default build/fuzz/fuzz_work)
#   (after: cmake --preset fuzz && cmake --build --preset fuzz)
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=${1:-1000000}
shift || true
bin=build/fuzz/tests/fuzz
work=${FUZZ_WORK:-build/fuzz/fuzz_work}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(commonroad tracks_csv opv2v safetensors wire_messages config_yaml)

seed() {  # seed TARGET NAME: writes stdin as one seed file
  mkdir -p "$work/corpus/$1"
  cat > "$work/corpus/$1/$2"
}

rm -rf "$work/corpus"
seed commonroad peach.xml < deploy/data/commonroad/USA_Peach-4_8_T-1.xml
printf 'scene_id,track_id,timestamp_s,type,x_m,y_m,heading_rad,speed_mps,length_m,width_m\npeach,7,0.1,truck,-8.18,14.46,-2.77,5.2,12.1,2.5\npeach,7,0.2,truck,-8.6,14.1,-2.77,5.3,12.1,2.5\n' \
  | seed tracks_csv two_rows.csv
{ printf '\x00'; printf 'lidar_pose: [10, 20, 2, 0, 90, 0]\ntrue_ego_pose: [10.5, 20.0, 0.3, 1.0, 90.0, -2.0]\nvehicles:\n  1045:\n    angle: [0.0, 100.0, 0.0]\n    center: [0.0, 0.0, 0.7]\n    extent: [2.4, 1.0, 0.75]\n    location: [13.0, 25.0, 0.5]\n    speed: 36.0\n'; } \
  | seed opv2v frame.yaml
python3 -c "import struct,sys; sys.stdout.buffer.write(b'\x01'+struct.pack('<8f',1,2,3,0.5,4,5,6,0.25))" | seed opv2v two_points.bin
{ printf '\x02'; printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3 0.5\n'; } \
  | seed opv2v one_point.pcd
python3 - "$work/corpus/safetensors" <<'PY'
import json, os, struct, sys
os.makedirs(sys.argv[1], exist_ok=True)
header = json.dumps({"__metadata__": {"hidden": "4"},
                     "w": {"dtype": "F32", "shape": [2, 2], "data_offsets": [0, 16]}}).encode()
with open(os.path.join(sys.argv[1], "small.safetensors"), "wb") as f:
    f.write(struct.pack("<Q", len(header)) + header + struct.pack("<4f", 1, 2, 3, 4))
PY
python3 -c "import os,sys; sys.stdout.buffer.write(os.urandom(256))" | seed wire_messages random.bin
i=0
for f in deploy/scenarios/t_junction.yaml deploy/experiments/default.yaml deploy/deployments/default/cav1.yaml \
         deploy/deployments/default/fusion.yaml deploy/deployments/default/risk.yaml \
         deploy/deployments/default/planner_cav1.yaml deploy/deployments/default/world.yaml \
         deploy/dds/multi_host_unicast.yaml deploy/deployments/default/recorder.yaml; do
  { printf "\\x$(printf '%02x' $i)"; cat "$f"; } | seed config_yaml "$(basename "$f")"
  i=$((i + 1))
done

status=0
printf '%-14s %10s %8s %8s %8s %8s  %s\n' target runs cov ft corpus seconds result
for t in "${targets[@]}"; do
  mkdir -p "$work/findings/$t" "$work/logs"
  log="$work/logs/$t.log"
  start=$(date +%s)
  set +e
  max_len=65536
  [ "$t" = commonroad ] && max_len=300000  # the seed recording is 270 kB
  "$bin/fuzz_$t" -runs="$runs" -max_len=$max_len -max_total_time=600 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/findings/$t/" "$work/corpus/$t" > "$log" 2>&1
  code=$?
  set -e
  secs=$(( $(date +%s) - start ))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  last=$(grep -E '#[0-9]+.*cov:' "$log" | tail -1 || true)
  cov=$(echo "$last" | grep -o 'cov: [0-9]*' | grep -o '[0-9]*' || echo -)
  ft=$(echo "$last" | grep -o 'ft: [0-9]*' | grep -o '[0-9]*' || echo -)
  corp=$(echo "$last" | grep -o 'corp: [0-9]*' | grep -o '[0-9]*' || echo -)
  result=ok
  if [ $code -ne 0 ]; then result="FOUND (exit $code): $(ls "$work/findings/$t" | head -1) - $log"; status=1; fi
  printf '%-14s %10s %8s %8s %8s %8s  %s\n' "$t" "$execs" "$cov" "$ft" "$corp" "$secs" "$result"
done
exit $status
