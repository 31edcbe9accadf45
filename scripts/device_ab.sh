#!/usr/bin/env bash
# An A/B of two builds on the GPU device, in one call: `bench views --earth both` on the real
# ETOPO5 and SRTM3 stores and their streamed flights, each build in turn, ROUNDS times (the
# first round of each build warms the clocks; compare the later ones). Results under $OUT.
#   here:   scripts/device_globe.sh --pack; cp OLD_BINARY .device/bin/terracast-base
#           (strip --strip-debug it first: the carry is 64 MiB in all)
#   device: scripts/device_ab.sh [BUILD...]   (default: base device; names under .device/bin/terracast-)
set -uo pipefail
# shellcheck source=scripts/device_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/device_env.sh"
unpack_stores
E=$D/test-stores/etopo5.tcs S=$D/test-stores/srtm3.tcs F=assets/flights
builds=("$@")
[ ${#builds[@]} -gt 0 ] || builds=(base device)
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader | tee "$OUT/gpu.txt"
for r in $(seq "${ROUNDS:-2}"); do
  for b in "${builds[@]}"; do
    B=.device/bin/terracast-$b
    echo "== round $r: $b ($(cat .device/bin/terracast-"$b".commit 2>/dev/null || echo "$b"))" | tee -a "$OUT/ab.txt"
    $B bench views etopo5="$E" srtm3="$S" --earth both --size "${SIZE:-1920x1080}" --repeats 5 --warmup 30 \
      --csv "$OUT/views_${b}_$r.csv" > "$OUT/views_${b}_$r.md" 2>&1
    grep -E '\| pixel' "$OUT/views_${b}_$r.md" | cut -d'|' -f2-10 | tee -a "$OUT/ab.txt"
    [ "${FLIGHTS:-1}" = 1 ] || continue
    for spec in "etopo5 $E etopo5_globe 20" "srtm3 $S srtm3_coast 3"; do
      set -- $spec
      $B bench "$2" --flight "$F/$3.csv" --sizes "${SIZE:-1920x1080}" --height-scale "$4" --load frames \
        --csv "$OUT/flight_${1}_${b}_$r.csv" 2>&1 | grep -E '^\| [0-9]' | sed "s/^/$1 /" | tee -a "$OUT/ab.txt"
    done
  done
done
