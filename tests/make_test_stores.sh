#!/usr/bin/env bash
# Builds the real-data stores the tests read (idempotent). Usage: TERRACAST DATA_DIR OUT_DIR
set -euo pipefail
tc=$1 data=$2 out=$3
mkdir -p "$out"
for spec in etopo5.tif:etopo5 N57E011.hgt:srtm3 olinda_dem_utm25s.tif:olinda; do
  src=$data/${spec%%:*} dst=$out/${spec##*:}.tcs
  if [ ! -f "$src" ]; then echo "missing $src: run scripts/fetch_data.sh" >&2; exit 1; fi
  # Rebuild when the source or the binary is newer than the store.
  if [ -f "$dst/manifest.txt" ] && [ "$dst/manifest.txt" -nt "$src" ] && [ "$dst/manifest.txt" -nt "$tc" ]; then continue; fi
  ts=512; [ "${spec##*:}" = olinda ] && ts=32  # several levels and tiles for the small DEM
  "$tc" build "$src" -o "$dst" --force --quiet --tile-size $ts
done
echo "test stores ready in $out"
