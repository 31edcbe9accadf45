#!/usr/bin/env bash
# Peak RSS of `terracast build` (out of core): the real 10800x5400 Marble mosaic and a SYNTHETIC
# streamed input of at least 4 GB of float32 (40000 x 27000 = 4.32 GB), plus their times.
# Needs scripts/demo.sh (or fetch_data.sh + a build) first. Writes into a temp dir it removes.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
TC=build/app/terracast
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
echo "| input | samples | float32 bytes | levels | store MiB | peak RSS MiB | wall s |"
echo "|---|---|---:|---:|---:|---:|---:|"
for spec in "data/marble_srtm3.tif:10800x5400" "synthetic:fractal:40000x27000:7:40000x27000"; do
  src=${spec%:*} dims=${spec##*:}
  w=${dims%x*} h=${dims#*x}
  /usr/bin/time -v "$TC" build "$src" -o "$T/s.tcs" --force > "$T/out.txt" 2> "$T/time.txt"
  rss=$(awk -F: '/Maximum resident/ {print $2}' "$T/time.txt")
  wall=$(awk '/Elapsed \(wall clock\)/ {print $NF}' "$T/time.txt")
  levels=$(awk '/^levels/ {print $2}' "$T/s.tcs/manifest.txt")
  mib=$(du -sm "$T/s.tcs" | cut -f1)
  label=$src; [[ $src == synthetic:* ]] && label="$src (SYNTHETIC)"
  echo "| $label | ${w}x${h} | $((w * h * 4)) | $levels | $mib | $((rss / 1024)) | $wall |"
  rm -rf "$T/s.tcs"
done
