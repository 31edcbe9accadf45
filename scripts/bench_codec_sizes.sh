#!/usr/bin/env bash
# Store sizes and build times by tile codec (issue 13, docs/BENCHMARKS.md): the real rasters of
# data/ built --codec raw and --codec zstd, against the source file's size (the issue's target:
# a store at most 1.5x its source GeoTIFF). Lossless: test_codec checks every tile bit-identical.
#   scripts/bench_codec_sizes.sh [TC]   (default build/app/terracast)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
TC=${1:-build/app/terracast}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
echo "terracast $(git rev-parse --short HEAD), $(nproc) cores"
echo "| source | samples | source MiB | raw store MiB | zstd store MiB | zstd / source | raw / zstd | build raw s | build zstd s |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|"
for src in data/etopo5.tif data/marble_srtm3.tif data/N57E011.hgt data/olinda_dem_utm25s.tif; do
  declare -A mib secs
  for c in raw zstd; do
    s=$(date +%s.%N)
    "$TC" build "$src" --codec "$c" -o "$T/$c.tcs" --quiet
    secs[$c]=$(awk -v a="$s" -v b="$(date +%s.%N)" 'BEGIN {printf "%.2f", b - a}')
    mib[$c]=$(du -sb "$T/$c.tcs" | awk '{printf "%.2f", $1 / 1048576}')
  done
  smib=$(stat -c %s "$src" | awk '{printf "%.2f", $1 / 1048576}')
  dims=$(awk '/^size/ {print $2 "x" $3}' "$T/raw.tcs/manifest.txt")
  awk -v s="$src" -v d="$dims" -v sm="$smib" -v r="${mib[raw]}" -v z="${mib[zstd]}" -v br="${secs[raw]}" -v bz="${secs[zstd]}" \
    'BEGIN {printf "| %s | %s | %s | %s | %s | %.2f | %.2f | %.2f | %.2f |\n", s, d, sm, r, z, z / sm, r / z, br, bz}'
  rm -rf "$T/raw.tcs" "$T/zstd.tcs"
done
