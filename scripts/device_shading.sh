#!/usr/bin/env bash
# Issue 4 on the GPU device: the cost of plain / colour-mapped / textured / split shading at the
# paper's three resolutions (`terracast-device bench shading`), and the colour-layer alignment tests on the
# NVIDIA driver. Needs the carried .gl/ and .device/ (scripts/device_bundle.sh, with
# bin/test_color_layer). Results: $OUT/shading.tar.gz.
set -uo pipefail
# shellcheck source=scripts/device_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/device_env.sh"
unpack_stores
R=/tmp/tc-shading
mkdir -p "$R"
nvidia-smi --query-gpu=name,driver_version --format=csv | tee "$R/gpu.txt"
cat .device/bin/terracast-device.commit | tee -a "$R/gpu.txt"
[ -x .device/bin/test_color_layer ] && TC_STORE_DIR=$D/test-stores .device/bin/test_color_layer > "$R/test_color_layer.txt" 2>&1
echo "test_color_layer exit $?"; tail -3 "$R/test_color_layer.txt"
.device/bin/terracast-device bench shading --sizes "${SIZES:-1024x768,1280x1024,1920x1080}" --repeats "${REPEATS:-7}" \
  --csv "$R/shading.csv" etopo5="$D/test-stores/etopo5.tcs" olinda="$D/test-stores/olinda.tcs" 2>&1 | tee "$R/shading.md"
tar czf "$OUT/shading.tar.gz" -C "$R" .
