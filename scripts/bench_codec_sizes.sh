#!/usr/bin/env bash
# Store sizes and build times by tile codec (issue 13, docs/BENCHMARKS.md): the real rasters of
# data/ built --codec raw, zstd, lerc:0 (lossless) and lerc:0.01 (within 1 cm), against the source
# file's size (the issue's target: a store at most 1.5x its source GeoTIFF). test_codec checks
# zstd and lerc:0 tiles bit-identical, lossy lerc within its error and conservative.
#   scripts/bench_codec_sizes.sh [TC]   (default build/app/terracast)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
TC=${1:-build/app/terracast}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
codecs=(raw zstd lerc:0 lerc:0.01)
echo "terracast $(git rev-parse --short HEAD), $(nproc) cores"
echo "| source | samples | source MiB | raw MiB | zstd MiB | lerc:0 MiB | lerc:0.01 MiB | best / source | build s (raw, zstd, lerc:0, lerc:0.01) |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---|"
for src in data/etopo5.tif data/marble_srtm3.tif data/N57E011.hgt data/olinda_dem_utm25s.tif; do
  mib=() secs=()
  for c in "${codecs[@]}"; do
    s=$(date +%s.%N)
    "$TC" build "$src" --codec "$c" -o "$T/store.tcs" --quiet --force
    secs+=("$(awk -v a="$s" -v b="$(date +%s.%N)" 'BEGIN {printf "%.2f", b - a}')")
    mib+=("$(du -sb "$T/store.tcs" | awk '{printf "%.2f", $1 / 1048576}')")
    [ "$c" = raw ] && dims=$(awk '/^size/ {print $2 "x" $3}' "$T/store.tcs/manifest.txt")
    rm -rf "$T/store.tcs"
  done
  smib=$(stat -c %s "$src" | awk '{printf "%.2f", $1 / 1048576}')
  best=$(printf '%s\n' "${mib[@]:1}" | sort -g | head -1)
  awk -v s="$src" -v d="$dims" -v sm="$smib" -v r="${mib[0]}" -v z="${mib[1]}" -v l0="${mib[2]}" -v l1="${mib[3]}" \
    -v b="$best" -v t="${secs[*]}" \
    'BEGIN {gsub(/ /, ", ", t); printf "| %s | %s | %s | %s | %s | %s | %s | %.2f | %s |\n", s, d, sm, r, z, l0, l1, b / sm, t}'
done
