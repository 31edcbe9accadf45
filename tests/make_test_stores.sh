#!/usr/bin/env bash
# Builds the real-data stores the tests read (idempotent). Usage: TERRACAST DATA_DIR OUT_DIR
set -euo pipefail
tc=$1 data=$2 out=$3
mkdir -p "$out"
for spec in etopo5.tif:etopo5 N57E011.hgt:srtm3 olinda_dem_utm25s.tif:olinda; do
  src=$data/${spec%%:*} dst=$out/${spec##*:}.tcs
  if [ ! -f "$src" ]; then echo "missing $src: run scripts/fetch_data.sh" >&2; exit 1; fi
  ts=512; [ "${spec##*:}" = olinda ] && ts=32  # several levels and tiles for the small DEM
  # Colour layers (issue 4): Blue Marble on ETOPO5 by its extent, Landsat 7 RGB on Olinda by its
  # own georeference (28.5 m on the 90 m DEM), in small tiles so that it has several levels.
  color=()
  case "${spec##*:}" in
    etopo5) color=(--color "$data/earth-blue-marble.jpg" --color-extent -180,-90,180,90 --color-name bluemarble) ;;
    olinda) color=(--color "$data/L7_ETMs.tif" --color-bands 3,2,1 --color-stretch auto --color-tile-size 64 --color-name landsat) ;;
  esac
  # Rebuild when the source or the binary is newer than the store, or its colour layer (named by
  # the last argument) is missing.
  layer=""; [ "${#color[@]}" -gt 0 ] && layer="$dst/color/${color[-1]}.tcs"
  if [ -f "$dst/manifest.txt" ] && [ "$dst/manifest.txt" -nt "$src" ] && [ "$dst/manifest.txt" -nt "$tc" ] &&
     { [ -z "$layer" ] || [ -f "$layer/manifest.txt" ]; }; then continue; fi
  "$tc" build "$src" -o "$dst" --force --quiet --tile-size $ts "${color[@]}"
done
echo "test stores ready in $out"
