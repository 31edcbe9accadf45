#!/usr/bin/env bash
# Issues 12 and 15 on the GPU device, in one call: the globe against the flat frame per view, then
# the streamed flights at 1920x1080 and 3840x2160 with the deterministic load model (--load
# frames) and with real I/O (--load threads, 3 runs: the spread), the refinement's cost on the
# same flights (none, linear, bicubic at the default --max-error), and the CPU backend on the
# device's cores. Real ETOPO5 and SRTM3 stores, and a SYNTHETIC 8192^2 city at 0.25 m built there.
#   here:   scripts/device_globe.sh --pack      (carry .device and .gl)
#   device: scripts/device_perf.sh              (results under $OUT, one archive plus the logs)
set -uo pipefail
# shellcheck source=scripts/device_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/device_env.sh"
unpack_stores
B=.device/bin/terracast-device
F=assets/flights
R=/tmp/tc-perf
mkdir -p "$R"
pack() { tar czf "$OUT/perf.tar.gz" -C "$R" .; }
run() { echo "== $*" | tee -a "$R/log.txt"; "$@" >> "$R/log.txt" 2>&1; echo "exit $?" | tee -a "$R/log.txt"; pack; }
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv,noheader | tee "$R/gpu.txt"
echo "terracast-device $(cat .device/bin/terracast-device.commit), $(nproc) cores" | tee -a "$R/gpu.txt"
E=$D/test-stores/etopo5.tcs S=$D/test-stores/srtm3.tcs
[ -d /tmp/city.tcs ] || run $B build synthetic:city:8192x8192 -o /tmp/city.tcs --quiet
# Issue 12: the globe against the flat frame, per view.
[ "${GLOBE:-1}" = 1 ] &&
  run $B bench views etopo5="$E" srtm3="$S" --earth both --size 1920x1080 --repeats 5 --warmup 50 --csv "$R/globe_views.csv"
# Issue 15: flights. frames: the same tiles in the same frames every run; threads: real I/O, 3 runs.
for spec in "etopo5 $E etopo5_globe 20" "srtm3 $S srtm3_coast 3" "city /tmp/city.tcs city_low_fast 1"; do
  set -- $spec
  run $B bench "$2" --flight "$F/$3.csv" --sizes 1920x1080,3840x2160 --height-scale "$4" --load frames \
    --csv "$R/flight_$1_frames.csv" --frames-csv "$R/frames_$1_frames.csv"
  run $B bench "$2" --flight "$F/$3.csv" --sizes 1920x1080 --height-scale "$4" --load threads --runs 3 \
    --csv "$R/flight_$1_threads.csv"
done
# Refinement's cost at the default --max-error: none, linear, bicubic (flat frame: the globe
# refines linear only), interleaved REFINE_ROUNDS times (1).
for i in $(seq "${REFINE_ROUNDS:-1}"); do
  for spec in "etopo5 $E etopo5_globe 20" "srtm3 $S srtm3_coast 3" "city /tmp/city.tcs city_low_fast 1"; do
    set -- $spec
    for r in none linear bicubic; do
      run $B bench "$2" --flight "$F/$3.csv" --sizes 1920x1080 --height-scale "$4" --earth flat --refine "$r" \
        --csv "$R/refine_$1_${r}_$i.csv" --quiet
    done
  done
done
# The CPU backend on every core of the device against its GL backend (same view).
run $B bench cpu "$S" --size 1280x720 --camera 57.3,11.2,3000,45,-20 --repeats 5
run $B bench cpu "$E" --size 1280x720 --repeats 5
cat "$R/log.txt" | grep -v '^$' | tail -80
pack
