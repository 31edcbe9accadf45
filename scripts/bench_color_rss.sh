#!/usr/bin/env bash
# Peak RSS of building colour layers out of core (issue 13, docs/BENCHMARKS.md): SYNTHETIC
# imagery the size of Blue Marble (86,400 x 43,200 texels, 14.9 GB as RGBA8) on the real ETOPO5
# store, and a SYNTHETIC 0.1 m orthophoto the full width of a City-2-size store (209,000 texels
# across 20.9 km; a strip of ROWS rows of it: the builder's memory depends on the width, the disk
# on the area, and the whole 220 GB orthophoto does not fit this machine's disk). Each layer is
# built, timed (/usr/bin/time -v) and removed.
#   scripts/bench_color_rss.sh [TC] [ROWS]   (defaults: build/app/terracast 8192)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
TC=${1:-build/app/terracast} ROWS=${2:-8192}
T=$(mktemp -d -p "${TC_BENCH_DIR:-/tmp}")
trap 'rm -rf "$T"' EXIT
# The heights: ETOPO5 as built by the tests' fixture (its colour layers left out), and a
# SYNTHETIC city of City 2's extent (83,600 x 105,200 at 0.25 m) sampled at 10 m.
mkdir -p "$T/etopo5.tcs" && cp build/test-stores/etopo5.tcs/manifest.txt build/test-stores/etopo5.tcs/level_* "$T/etopo5.tcs/"
"$TC" build synthetic:city:2090x2630:10 -o "$T/city.tcs" --quiet
read -r cw ce cs cn < <(awk '/^geotransform/ {x0=$2; dx=$3; y0=$4; dy=$5} /^size/ {w=$2; h=$3}
  END {printf "%.6f %.6f %.6f %.6f\n", x0, x0 + dx * w, y0 + dy * h, y0}' "$T/city.tcs/manifest.txt")
strip_s=$(awk -v n="$cn" -v r="$ROWS" 'BEGIN {printf "%.6f", n - 0.1 * r}')
echo "terracast $(git rev-parse --short HEAD), $(nproc) cores"
echo "| colour layer | texels | RGBA8 bytes | levels | layer MiB | peak RSS MiB | wall s |"
echo "|---|---|---:|---:|---:|---:|---:|"
run() {  # store name spec W H [extent]
  local store=$1 name=$2 spec=$3 w=$4 h=$5 ext=${6:-}
  local extra=()
  [ -n "$ext" ] && extra=(--color-extent "$ext")
  /usr/bin/time -v "$TC" build --color "$spec" --color-name "$name" "${extra[@]}" -o "$T/$store" --quiet \
    > "$T/out.txt" 2> "$T/time.txt" || { cat "$T/time.txt"; exit 1; }
  local rss wall levels mib
  rss=$(awk -F: '/Maximum resident/ {print $2}' "$T/time.txt")
  wall=$(awk '/Elapsed \(wall clock\)/ {print $NF}' "$T/time.txt")
  levels=$(awk '/^levels/ {print $2}' "$T/$store/color/$name.tcs/manifest.txt")
  mib=$(du -sm "$T/$store/color/$name.tcs" | cut -f1)
  echo "| $spec (SYNTHETIC) on $store | ${w}x${h} | $((w * h * 4)) | $levels | $mib | $((rss / 1024)) | $wall |"
  rm -rf "$T/$store/color/$name.tcs"
}
run etopo5.tcs marble synthetic:imagery:86400x43200 86400 43200
run city.tcs ortho "synthetic:imagery:209000x$ROWS" 209000 "$ROWS" "$cw,$strip_s,$ce,$cn"
