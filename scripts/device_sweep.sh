#!/usr/bin/env bash
# Issue 14 on the GPU device: `bench sweep` at 1920x1080 on the real ETOPO5 and SRTM3 stores and
# the SYNTHETIC city (8192^2 at 0.25 m, built there) (the knob's values, the expert grid, the
# baselines; errors against the dense CPU reference on every core). Needs the carried .gl/ and .device/ (scripts/device_globe.sh --pack). Results under $OUT.
set -uo pipefail
# shellcheck source=scripts/device_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/device_env.sh"
unpack_stores
B=.device/bin/terracast-device
SIZE=${SIZE:-1920x1080}
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader | tee "$OUT/gpu.txt"
echo "terracast-device $(cat .device/bin/terracast-device.commit), $(nproc) cores" | tee -a "$OUT/gpu.txt"
[ -d /tmp/city.tcs ] || $B build synthetic:city:8192x8192 -o /tmp/city.tcs > "$OUT/city_build.txt" 2>&1
for s in ${STORES:-city srtm3 etopo5}; do
  store="$D/test-stores/$s.tcs"
  [ "$s" = city ] && store=/tmp/city.tcs
  timeout "${PER_STORE_S:-280}" $B bench sweep --size "$SIZE" --grid "${GRID:-full}" --repeats 5 --warmup 50 \
    --csv "$OUT/sweep_${s}.csv" "$s=$store" 2>&1 | tee "$OUT/sweep_${s}.md"
done
