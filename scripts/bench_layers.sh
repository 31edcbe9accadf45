#!/usr/bin/env bash
# What each colour layer of a stack costs (issue 13): `bench layers` on the real ETOPO5 store
# (its files linked, not copied) with its real Blue Marble layer and two SYNTHETIC imagery layers,
# one coarser (2048 x 1024) and one finer (8192 x 4096): 1, 2, 3 layers drawn against the
# colour-mapped frame, and each layer's GPU memory.
#   scripts/bench_layers.sh [TERRACAST] [SIZE] [REPEATS] [WARMUP]    (writes build/bench-layers/)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
T=${1:-build/app/terracast}
SIZE=${2:-1920x1080}
REPEATS=${3:-5}
WARMUP=${4:-100}
src=${TC_STORE_DIR:-build/test-stores}/etopo5.tcs
out=build/bench-layers
s=$out/etopo5_stack.tcs
if [ ! -d "$s/color/fine.tcs" ]; then
  rm -rf "$s" && mkdir -p "$s/color"
  for f in "$src"/manifest.txt "$src"/level_*; do ln -s "$(realpath "$f")" "$s/"; done
  ln -s "$(realpath "$src/color/bluemarble.tcs")" "$s/color/bluemarble.tcs"
  "$T" build --color synthetic:imagery:2048x1024 --color-name coarse -o "$s" --quiet
  "$T" build --color synthetic:imagery:8192x4096 --color-name fine -o "$s" --quiet
fi
"$T" bench layers etopo5="$s" --sizes "$SIZE" --repeats "$REPEATS" --warmup "$WARMUP" --csv "$out/layers.csv" |
  tee "$out/layers.md"
