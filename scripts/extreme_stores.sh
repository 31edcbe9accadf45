#!/usr/bin/env bash
# Builds the special SYNTHETIC DSMs of the extreme-camera benchmark (issue 11) as tiny GeoTIFFs
# (GDAL's gdal_translate from ESRI ASCII grids written here) and their stores, plus a small
# SYNTHETIC city store. Idempotent. Usage: scripts/extreme_stores.sh TERRACAST OUT_DIR
#   flat      64 x 64, every cell 100 m (H_min = H_max)
#   one       1 x 1, 250 m
#   spiky     64 x 64 at 0 m with one cell 8000 m high
#   negative  64 x 64, -4100 .. -100 m (all below the datum)
#   holes     64 x 64 hills with nodata holes (blocks, a row, a column, single cells)
#   city      synthetic:city:1024x1024:0.5:7 (UTM 32N, 0.5 m cells)
# Then: terracast bench extremes flat=OUT/flat.tcs ... (see docs/BENCHMARKS.md).
set -euo pipefail
tc=$1 out=$2
mkdir -p "$out"
grid() {  # NAME NCOLS NROWS AWK-EXPRESSION-OF(c, r) -> $out/NAME.asc
  local name=$1 nc=$2 nr=$3 expr=$4
  awk -v nc="$nc" -v nr="$nr" 'BEGIN {
    printf "ncols %d\nnrows %d\nxllcorner 11.0\nyllcorner 57.0\ncellsize 0.000833333333333\nNODATA_value -9999\n", nc, nr
    for (r = 0; r < nr; ++r) { line = ""; for (c = 0; c < nc; ++c) { line = line sprintf("%s%.3f", c ? " " : "", '"$expr"') } print line }
  }' > "$out/$name.asc"
}
grid flat 64 64 '100'
grid one 1 1 '250'
grid spiky 64 64 '(c == 21 && r == 37) ? 8000 : 0'
grid negative 64 64 '-2100 + 2000 * sin(c / 7.0) * cos(r / 9.0)'
grid holes 64 64 '((c >= 10 && c < 18 && r >= 20 && r < 30) || r == 45 || c == 50 || (c * 7 + r * 13) % 29 == 0) ? -9999 : 300 + 200 * sin(c / 5.0) * cos(r / 6.0)'
for name in flat one spiky negative holes; do
  tif=$out/$name.tif dst=$out/$name.tcs
  gdal_translate -q -of GTiff -a_srs EPSG:4326 "$out/$name.asc" "$tif"
  "$tc" build "$tif" -o "$dst" --force --quiet --tile-size 16
done
[ -f "$out/city.tcs/manifest.txt" ] || "$tc" build synthetic:city:1024x1024:0.5:7 -o "$out/city.tcs" --force --quiet --tile-size 64
echo "extreme stores ready in $out"
