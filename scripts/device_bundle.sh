#!/usr/bin/env bash
# Packs what scripts/device_bench.sh needs into .device/ (git-ignored, carried to the device):
# the device build of terracast and the GPU tests, the shared libraries the device lacks, and
# the real stores, compressed.
# Run after scripts/demo.sh (stores/) and the tests (build/test-stores/).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
rm -rf .device && mkdir -p .device/bin .device/lib .device/stores
cp build/app/terracast-device build/tests/test_gpu_reference build/tests/test_color_layer build/tests/test_refine "$(command -v zstd)" .device/bin/
git rev-parse --short HEAD > .device/bin/terracast-device.commit
# The shared libraries terracast-device needs beyond a bare Debian/Ubuntu base
# (ldd build/app/terracast-device). Its camera sets travel in the tree (assets/bench/).
for l in libepoxy.so.0 libGeographicLib.so.23 liblz4.so.1 libOpenColorIO.so.2.1 libImath-3_1.so.29 libpystring.so.0 \
         libyaml-cpp.so.0.7 libexpat.so.1; do
  cp -L "/usr/lib/x86_64-linux-gnu/$l" .device/lib/
done
(cd build/test-stores && tar cf - etopo5.tcs srtm3.tcs olinda.tcs) | zstd -q -T0 -12 --long=27 -o .device/stores/test-stores.tar.zst
# The Marble store (streaming flights) only when asked: with the colour layers the carry limit
# (64 MiB) does not hold both. STORES=all adds it.
if [ "${STORES:-test}" = all ]; then
  (cd stores && tar cf - marble.tcs olinda.tcs) | zstd -q -T0 -12 --long=27 -o .device/stores/stores.tar.zst
fi
du -sh .device
