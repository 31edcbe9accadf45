#!/usr/bin/env bash
# The viewshed on the GPU device (issue 16): terracast-device bench viewshed, the GPU beside the
# CPU on every core, on the real SRTM3 store (Gothenburg's hills, 30 m up) at several radii and on
# ETOPO5 (the Alps, 100 m up). PROJ's database and EGM96 grid travel in .device/stores/proj.tar.zst
# (the device has no proj-data): SRTM3's heights are above the geoid.
#   here:   scripts/device_globe.sh --pack, then .device/stores/proj.tar.zst from /usr/share/proj
#           (proj.db, egm96_15.gtx)
#   device: scripts/device_viewshed.sh   (carry .device and .gl) -> $OUT/viewshed.md
set -uo pipefail
# shellcheck source=scripts/device_env.sh
source "$(dirname "${BASH_SOURCE[0]}")/device_env.sh"
unpack_stores
mkdir -p "$D/proj"
[ -f "$D/proj/proj.db" ] || .device/bin/zstd -d -q -c .device/stores/proj.tar.zst | tar xf - -C "$D/proj"
export PROJ_DATA=$D/proj PROJ_LIB=$D/proj PROJ_NETWORK=OFF
B=.device/bin/terracast-device
{
  nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
  echo "terracast-device $(cat .device/bin/terracast-device.commit)"
  for r in 4000 8000 16000 32000; do
    echo; echo "SRTM3, observer 57.70, 11.97, 30 m up, radius $r m"
    $B bench viewshed "$D/test-stores/srtm3.tcs" --observer "57.70, 11.97" --observer-height 30 --radius "$r" --repeats 3
  done
  for r in 300000 1000000; do
    echo; echo "ETOPO5, observer 46.5, 8.0 (the Alps), 100 m up, radius $r m"
    $B bench viewshed "$D/test-stores/etopo5.tcs" --observer "46.5, 8.0" --observer-height 100 --radius "$r" --repeats 3
  done
} 2>&1 | tee "$OUT/viewshed.md"
