#!/usr/bin/env bash
# Streaming flights on the GPU device (issue 3): the real stores, and a SYNTHETIC City-2-size
# store built on the device's own disk (CITY=1), and a SYNTHETIC Blue-Marble-size global grid
# (GLOBAL=1). Needs the same carried .gl/ and .device/ as
# device_bench.sh. Results: $OUT/stream.tar.gz.
set -uo pipefail
# shellcheck source=scripts/device_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/device_env.sh"
unpack_stores
R=/tmp/tc-stream
mkdir -p "$R"
B=.device/bin/terracast-device
F=assets/flights
SIZES=${SIZES:-1024x768,1280x1024,1920x1080}
# Results are re-packed after every step, so a call cut short still brings back what it finished.
pack() { tar czf "$OUT/stream.tar.gz" -C "$R" .; }
run() { echo "== $*" | tee -a "$R/log.txt"; "$@" 2>&1 | tee -a "$R/log.txt" | tail -6; pack; }
if [ "${REAL:-1}" = 1 ]; then
  run $B bench "$D/test-stores/etopo5.tcs" --flight $F/etopo5_globe.csv --sizes "$SIZES" --height-scale 20 --csv "$R/etopo5.csv" --json "$R/etopo5.json"
  run $B bench "$D/stores/marble.tcs" --flight $F/etopo5_globe.csv --sizes "$SIZES" --height-scale 20 --csv "$R/marble.csv"
  run $B bench "$D/test-stores/srtm3.tcs" --flight $F/srtm3_coast.csv --sizes "$SIZES" --height-scale 3 --csv "$R/srtm3.csv"
fi
if [ "${FLIGHT_AB:-0}" = 1 ] && [ -x .device/bin/terracast-device-base ]; then
  # Streaming A/B: the baseline build's flights and the current build's, interleaved, 1920x1080.
  for i in 1 2; do
    for s in "etopo5 $D/test-stores/etopo5.tcs etopo5_globe 20" "marble $D/stores/marble.tcs etopo5_globe 20" \
             "srtm3 $D/test-stores/srtm3.tcs srtm3_coast 3"; do
      set -- $s
      run .device/bin/terracast-device-base bench "$2" --flight "$F/$3.csv" --sizes 1920x1080 --height-scale "$4" --csv "$R/ab_flight_base_$1_$i.csv"
      run $B bench "$2" --flight "$F/$3.csv" --sizes 1920x1080 --height-scale "$4" --csv "$R/ab_flight_new_$1_$i.csv" --frames-csv "$R/frames_$1_$i.csv"
    done
  done
  echo "flight A/B base $(cat .device/bin/terracast-device-base.commit) vs $(cat .device/bin/terracast-device.commit)" | tee -a "$R/log.txt"
fi
if [ "${BUDGETS:-0}" = 1 ]; then
  # The upload budget against the worst frame and the stall frames (Marble, 1920x1080).
  for mib in 2 4 8 16; do
    run $B bench "$D/stores/marble.tcs" --flight $F/etopo5_globe.csv --sizes 1920x1080 --height-scale 20 --upload-budget $mib --csv "$R/budget_$mib.csv"
  done
fi
if [ "${AB:-0}" = 1 ] && [ -x .device/bin/terracast-device-base ]; then
  # The spine benchmark, baseline build vs current, same warm GPU, back to back.
  stores="etopo5=$D/test-stores/etopo5.tcs marble=$D/stores/marble.tcs srtm3=$D/test-stores/srtm3.tcs olinda=$D/stores/olinda.tcs"
  # shellcheck disable=SC2086
  run .device/bin/terracast-device-base bench views --size 1920x1080 --repeats 5 --warmup 100 --csv "$R/ab_base.csv" $stores
  # shellcheck disable=SC2086
  run .device/bin/terracast-device bench views --size 1920x1080 --repeats 5 --warmup 100 --csv "$R/ab_new.csv" $stores
  echo "A/B base $(cat .device/bin/terracast-device-base.commit) vs $(cat .device/bin/terracast-device.commit)" | tee -a "$R/log.txt"
fi
if [ "${GLOBAL:-0}" = 1 ]; then
  # SYNTHETIC Blue-Marble-size global grid from the ETOPO5 store; removed afterwards (disk).
  run /usr/bin/time -v $B build "synthetic:global:$D/test-stores/etopo5.tcs" -o "$D/global.tcs" --force
  du -sh "$D/global.tcs" | tee -a "$R/log.txt"
  run $B bench "$D/global.tcs" --flight $F/etopo5_globe.csv --sizes "$SIZES" --height-scale 20 --csv "$R/global.csv" --json "$R/global.json"
  rm -rf "$D/global.tcs"
fi
if [ "${CITY:-0}" = 1 ]; then
  df -h /tmp | tee -a "$R/log.txt"
  spec=${CITY_SPEC:-synthetic:city}
  [ -f "$D/city.tcs/manifest.txt" ] || run /usr/bin/time -v $B build "$spec" -o "$D/city.tcs" --force
  du -sh "$D/city.tcs" | tee -a "$R/log.txt"
  run /usr/bin/time -v $B bench "$D/city.tcs" --flight $F/city_low_fast.csv --sizes "$SIZES" --lod pixel --csv "$R/city.csv" --json "$R/city.json" --frames-csv "$R/city_frames.csv"
  # The upload copy on the render thread alone, for comparison (same store, same call).
  run $B bench "$D/city.tcs" --flight $F/city_low_fast.csv --sizes 1920x1080 --lod pixel --upload-threads 1 --csv "$R/city_1thread.csv"
  [ "${CITY_KEEP:-0}" = 1 ] || rm -rf "$D/city.tcs"
fi
nvidia-smi --query-gpu=name,driver_version,memory.used --format=csv | tee -a "$R/log.txt"
tar czf "$OUT/stream.tar.gz" -C "$R" .
