#!/usr/bin/env bash
# Runs the GPU-vs-CPU test and the benchmark on the lent NVIDIA machine (the `device` tool).
# Expects, carried in the working tree (both git-ignored):
#   .gl/      glvnd/EGL .debs (Debian's libegl1 libglvnd0 libopengl0 libgl1 libglx0 libgles2)
#   .device/  bin/{terracast-device,test_gpu_reference,zstd}, lib/ (libepoxy, libGeographicLib, liblz4, OCIO),
#             stores/{test-stores,stores}.tar.zst   (made by scripts/device_bundle.sh)
# Writes its results to $OUT/results.tar.gz.
set -uo pipefail
# shellcheck source=scripts/device_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/device_env.sh"
R=/tmp/tc-results  # everything lands here, then one archive under $OUT (8 files at most come back)
mkdir -p "$R"
unpack_stores
nvidia-smi --query-gpu=name,driver_version,clocks.sm,clocks.max.sm --format=csv | tee "$R/gpu.txt"
git rev-parse HEAD 2>/dev/null | tee -a "$R/gpu.txt"
TC_STORE_DIR=$D/test-stores .device/bin/test_gpu_reference > "$R/gpu_reference.txt" 2>&1
echo "test_gpu_reference exit $?"; tail -4 "$R/gpu_reference.txt"
stores="etopo5=$D/test-stores/etopo5.tcs marble=$D/stores/marble.tcs srtm3=$D/test-stores/srtm3.tcs olinda=$D/stores/olinda.tcs"
for size in ${SIZES:-1920x1080 1280x1024 1024x768}; do
  # shellcheck disable=SC2086
  .device/bin/terracast-device bench views --size "$size" --repeats "${REPEATS:-15}" --csv "$R/bench_$size.csv" $stores > "$R/bench_$size.md" 2>&1
  echo "bench views $size exit $?"
done
# A/B: a baseline build of terracast-device (a commit from issue 10 on: the same spelling)
# carried as bin/terracast-device-base runs in the same call, on the same warm GPU, interleaved
# with the current one (base, current, base, current).
if [ -x .device/bin/terracast-device-base ]; then
  for run in 1 2; do
    # shellcheck disable=SC2086
    .device/bin/terracast-device-base bench views --size 1920x1080 --repeats "${REPEATS:-15}" --csv "$R/ab_base_$run.csv" $stores > "$R/ab_base_$run.md" 2>&1
    # shellcheck disable=SC2086
    .device/bin/terracast-device bench views --size 1920x1080 --repeats "${REPEATS:-15}" --csv "$R/ab_new_$run.csv" $stores > "$R/ab_new_$run.md" 2>&1
  done
  echo "A/B: base $(cat .device/bin/terracast-device-base.commit 2>/dev/null) vs current $(cat .device/bin/terracast-device.commit 2>/dev/null)"
fi
cat "$R/bench_1920x1080.md"
tar czf "$OUT/results.tar.gz" -C "$R" .
