#!/usr/bin/env bash
# Raw against zstd and LERC tiles in streamed flights (issue 13, docs/BENCHMARKS.md): each store's
# flight from its raw store and from the same store built --codec zstd and --codec lerc:0.01
# (where $TC_ZSTD_DIR has it), alternated ROUNDS times in this one run (the tiles are read and
# decoded by the loader's workers); prints a table of the means and each codec's / raw frame rate.
#   scripts/bench_codec_flights.sh [TC] [SIZE] [STEP] [ROUNDS]   (defaults: build/app/terracast 320x180 0.25 2)
#   stores: $TC_STORE_DIR/{etopo5,srtm3}.tcs and $TC_ZSTD_DIR/{etopo5,srtm3}_{zstd,lerc}.tcs
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
TC=${1:-build/app/terracast} SIZE=${2:-320x180} STEP=${3:-0.25} ROUNDS=${4:-2}
S=${TC_STORE_DIR:-build/test-stores} Z=${TC_ZSTD_DIR:-build/test-stores-zstd}
for st in etopo5 srtm3; do
  [ -d "$Z/${st}_zstd.tcs" ] || { echo "no $Z/${st}_zstd.tcs: terracast build ... --codec zstd -o it first (scripts/device_globe.sh --pack does)"; exit 1; }
done
codecs=(raw zstd)
[ -d "$Z/etopo5_lerc.tcs" ] && [ -d "$Z/srtm3_lerc.tcs" ] && codecs+=(lerc)
out=$(mktemp -d)
echo "terracast $(git rev-parse --short HEAD 2>/dev/null || cat .device/bin/terracast-device.commit), $SIZE, step $STEP s, $ROUNDS rounds"
for r in $(seq "$ROUNDS"); do
  for spec in etopo5:etopo5_globe srtm3:srtm3_coast; do
    st=${spec%%:*} fl=${spec#*:}
    for c in "${codecs[@]}"; do
      store="$S/$st.tcs"
      [ "$c" != raw ] && store="$Z/${st}_$c.tcs"
      "$TC" bench "$store" --flight "assets/flights/$fl.csv" --sizes "$SIZE" --step "$STEP" --warmup 5 \
        --csv "$out/$st-$c-$r.csv" > "$out/$st-$c-$r.txt"
    done
  done
done
python3 - "$out" "$ROUNDS" "${codecs[@]}" <<'PY'
import csv, os, sys
out, rounds, codecs = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
def rows(st, c):
    rs = []
    for r in range(1, rounds + 1):
        with open(os.path.join(out, f"{st}-{c}-{r}.csv")) as f:
            rs += list(csv.DictReader(f))
    return rs
def col(rs, *names):
    for n in names:
        if n in rs[0]:
            return [float(x[n]) for x in rs]
    raise SystemExit(f"none of {names} in {list(rs[0].keys())}")
print("| store | tiles | mean fps (runs) | worst frame ms | tiles loaded | / raw fps |")
print("|---|---|---:|---:|---:|---:|")
for st in ("etopo5", "srtm3"):
    res = {}
    for c in codecs:
        rs = rows(st, c)
        fps = col(rs, "avg_fps", "fps")
        res[c] = sum(fps) / len(fps)
        worst = max(col(rs, "worst_ms", "max_ms"))
        loaded = sum(col(rs, "tiles_loaded")) / len(rs)
        ratio = f"{res[c] / res['raw']:.3f}" if c != "raw" else ""
        print(f"| {st} | {c} | {res[c]:.2f} ({', '.join(f'{v:.2f}' for v in fps)}) | {worst:.1f} | {loaded:.0f} | {ratio} |")
print("renderer:", rows("etopo5", "raw")[0].get("renderer", "?"))
PY
