#!/usr/bin/env bash
# Issue 5 on the GPU device: the paper's table 3 (avg fps and loss against no refinement at three
# resolutions) from streamed flights over SRTM3 and a SYNTHETIC City-2-size store built on the
# device's disk, and `terracast-device bench refine` (per-view cost, all tiles resident) on the real stores.
# Needs the carried .gl/ and .device/ (scripts/device_bundle.sh). Results: $OUT/refine.tar.gz.
set -uo pipefail
# shellcheck source=scripts/device_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/device_env.sh"
unpack_stores
R=/tmp/tc-refine
mkdir -p "$R"
B=.device/bin/terracast-device
F=assets/flights
SIZES=${SIZES:-1024x768,1280x1024,1920x1080}
pack() { tar czf "$OUT/refine.tar.gz" -C "$R" .; }
run() { echo "== $*" | tee -a "$R/log.txt"; "$@" 2>&1 | tee -a "$R/log.txt" | grep -E "^\| [0-9]" ; pack; }
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader | tee "$R/gpu.txt"
cat .device/bin/terracast-device.commit | tee -a "$R/gpu.txt"
# GPU against the CPU reference for each method, on this driver.
TC_STORE_DIR=$D/test-stores .device/bin/test_refine > "$R/test_refine.txt" 2>&1
echo "test_refine exit $?" | tee -a "$R/log.txt"; tail -1 "$R/test_refine.txt"
run $B bench refine --sizes "$SIZES" --repeats 5 --quality-size 96x72 --csv "$R/views.csv" \
  olinda="$D/test-stores/olinda.tcs" srtm3="$D/test-stores/srtm3.tcs"
for r in none linear bicubic; do
  run $B bench "$D/test-stores/srtm3.tcs" --flight $F/srtm3_coast.csv --sizes "$SIZES" --height-scale 3 --refine $r --csv "$R/srtm3_$r.csv"
done
if [ "${CITY:-1}" = 1 ]; then
  [ -f "$D/city.tcs/manifest.txt" ] || run $B build synthetic:city -o "$D/city.tcs" --force
  for r in none linear bicubic; do
    run $B bench "$D/city.tcs" --flight $F/city_low_fast.csv --sizes "$SIZES" --lod pixel --refine $r --csv "$R/city_$r.csv"
  done
fi
pack
