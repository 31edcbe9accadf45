#!/usr/bin/env bash
# terracast viewshed against GDAL's gdal_viewshed on the same DEM, observers and radii (issue 16):
# the real SRTM3 tile warped to UTM 32N at 90 m (gdal_viewshed measures distances in the CRS's
# units, so it needs a projected DEM), a store built from that file, four observers 10 m up at
# cell centres on the land east of the Kattegat, -cc 0.85714 against --refraction 1/7. Prints a
# markdown table: seconds of each (best of 3), terracast's nodes and patch tests per target (the
# work, machine-independent). How far the answers agree: test_viewshed (97.5 % cell for cell).
#   scripts/bench_viewshed.sh [TERRACAST] [GDAL_VIEWSHED]   (defaults: build/app/terracast, gdal_viewshed)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
TC=${1:-build/app/terracast} GV=${2:-gdal_viewshed}
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
gdalwarp -q -t_srs EPSG:32632 -tr 90 90 -r bilinear data/N57E011.hgt "$W/utm.tif"
"$TC" build "$W/utm.tif" -o "$W/utm.tcs" --quiet
read -r X0 DX Y0 DY < <(gdalinfo "$W/utm.tif" | awk -F'[(),]' '/^Origin/{x=$2;y=$3} /^Pixel Size/{print x, $2, y, $3}')
best() {  # best of 3 wall seconds of a command
  local b=0 t0 t1 d
  for _ in 1 2 3; do
    t0=$(date +%s%N); "$@" > "$W/last.txt" 2>&1; t1=$(date +%s%N)
    d=$((t1 - t0)); { [ "$b" = 0 ] || [ "$d" -lt "$b" ]; } && b=$d
  done
  printf '%d.%03d' $((b / 1000000000)) $(((b / 1000000) % 1000))
}
echo "| observer cell | radius m | cells | gdal_viewshed s | terracast s | ratio | nodes / target | patches / target |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|"
for ob in "600 150" "620 300" "650 550" "450 250"; do
  set -- $ob
  read -r x y < <(awk -v a="$X0" -v b="$DX" -v c="$Y0" -v d="$DY" -v i="$1" -v j="$2" 'BEGIN{printf "%.3f %.3f\n", a + (i + 0.5) * b, c + (j + 0.5) * d}')
  for r in 4000 8000 16000; do
    tg=$(best "$GV" -q -ox "$x" -oy "$y" -oz 10 -md "$r" -cc 0.85714 -ov 1 "$W/utm.tif" "$W/g.tif")
    tt=$(best "$TC" viewshed "$W/utm.tcs" --observer "32N $x $y" --observer-height 10 --radius "$r" \
      --out-of-range-value 1 -o "$W/t.tif")
    line=$(cat "$W/last.txt")
    nodes=$(sed -n 's/.* \([0-9.]*\) nodes and .*/\1/p' <<<"$line")
    patches=$(sed -n 's/.* nodes and \([0-9.]*\) patches.*/\1/p' <<<"$line")
    echo "| $1, $2 | $r | $(sed -n 's/.*, \([0-9]*\) within.*/\1/p' <<<"$line") | $tg | $tt | $(awk -v t="$tt" -v g="$tg" 'BEGIN{printf "%.0f", t / g}')× | $nodes | $patches |"
  done
done
