#!/usr/bin/env bash
# The globe against the flat frame in streamed flights (issue 12, docs/BENCHMARKS.md): each store's
# flight with --earth flat and --earth auto (the globe for a geographic store), alternated ROUNDS
# times in this one run, at one size; prints the per-run summaries and a table of the means and
# the globe / flat frame-rate ratio.
#   scripts/bench_globe_flights.sh [TC] [SIZE] [STEP] [ROUNDS]   (defaults: build/app/terracast 320x180 0.25 2)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
TC=${1:-build/app/terracast} SIZE=${2:-320x180} STEP=${3:-0.25} ROUNDS=${4:-2}
S=${TC_STORE_DIR:-build/test-stores}
out=$(mktemp -d)
echo "terracast $(git rev-parse --short HEAD 2>/dev/null || cat .device/bin/terracast-device.commit), $SIZE, step $STEP s, $ROUNDS rounds"
for r in $(seq "$ROUNDS"); do
  for spec in etopo5:etopo5_globe srtm3:srtm3_coast; do
    st=${spec%%:*} fl=${spec#*:}
    for e in flat auto; do
      "$TC" bench "$S/$st.tcs" --flight "assets/flights/$fl.csv" --sizes "$SIZE" --step "$STEP" --warmup 5 \
        --earth "$e" --csv "$out/$st-$e-$r.csv" > "$out/$st-$e-$r.txt"
    done
  done
done
python3 - "$out" "$ROUNDS" <<'PY'
import csv, glob, os, sys
out, rounds = sys.argv[1], int(sys.argv[2])
def rows(st, e):
    rs = []
    for r in range(1, rounds + 1):
        with open(os.path.join(out, f"{st}-{e}-{r}.csv")) as f:
            rs += list(csv.DictReader(f))
    return rs
keys = None
print("| store | earth | mean fps (runs) | worst frame ms | tiles loaded | globe / flat fps |")
print("|---|---|---:|---:|---:|---:|")
for st in ("etopo5", "srtm3"):
    res = {}
    for e in ("flat", "auto"):
        rs = rows(st, e)
        keys = list(rs[0].keys())
        def col(*names):
            for n in names:
                if n in rs[0]: return [float(x[n]) for x in rs]
            return [float("nan")] * len(rs)
        fps = col("avg_fps", "fps")
        worst = col("worst_ms", "max_ms")
        tiles = col("tiles_loaded")
        res[e] = sum(fps) / len(fps)
        ratio = "" if e == "flat" else f"{res['auto'] / res['flat']:.2f}x"
        print(f"| {st} | {e} | {res[e]:.2f} ({', '.join(f'{v:.2f}' for v in fps)}) | {max(worst):.1f} | {sum(tiles)/len(tiles):.0f} | {ratio} |")
print("renderer:", rows("etopo5", "flat")[0].get("renderer", "?"))
PY
