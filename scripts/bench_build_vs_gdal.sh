#!/usr/bin/env bash
# The pyramid build against the GDAL way of making the same thing (issue 15), per tile codec, in
# one run: `terracast build SRC --codec C` (512^2 float32 tiles, every level of the max pyramid)
# beside `gdal_translate` to a 512^2-tiled float32 GeoTIFF with the same codec and `gdaladdo -r
# average` (its internal overviews down to one block, the same codec), both on every core, the
# two interleaved ROUNDS times. Prints wall seconds (median), peak RSS, CPU use and bytes on disk,
# and GDAL / terracast as a ratio.
#   scripts/bench_build_vs_gdal.sh [SRC] [ROUNDS]   (defaults: data/marble_srtm3.tif, 3)
#   BASE=/path/to/older/terracast scripts/bench_build_vs_gdal.sh   also times an older build in the
#   same rounds (an A/B: its --codec zstd is level 9, lerc:0.01 as given).
# Needs scripts/fetch_data.sh and a build (build/app/terracast). Works in a temporary directory.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
SRC=${1:-data/marble_srtm3.tif} ROUNDS=${2:-3}
TC=${TC:-build/app/terracast}
[ -f "$SRC" ] || { echo "bench_build_vs_gdal: $SRC: no such file (run scripts/fetch_data.sh)" >&2; exit 1; }
[ -x "$TC" ] || { echo "bench_build_vs_gdal: $TC: not built (cmake --build build)" >&2; exit 1; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
size=$(gdalinfo "$SRC" | awk '/^Size is/ {gsub(",", ""); print $3 "x" $4}')
echo "source $SRC ($size), $(nproc) cores, terracast $(git rev-parse --short HEAD 2>/dev/null || echo '?'), $(gdalinfo --version | cut -d, -f1), $ROUNDS rounds"
# measure NAME CMD...: appends "wall_s rss_kib cpu_pct" to $T/NAME.txt
measure() {
  local name=$1
  shift
  /usr/bin/time -f "%e %M %P" -o "$T/time.txt" "$@" > "$T/out.txt" 2>&1 || { cat "$T/out.txt" >&2; exit 1; }
  tr -d '%' < "$T/time.txt" >> "$T/$name.txt"
}
# The GDAL way as one program (so that time measures both steps): gdal.sh OVR_CO OVR_ERR CO...
cat > "$T/gdal.sh" <<'SH'
set -e
src=$1 dst=$2 ovr=$3 err=$4 lvl=$5
shift 5
rm -f "$dst"
gdal_translate -q -of GTiff -ot Float32 -co TILED=YES -co BLOCKXSIZE=512 -co BLOCKYSIZE=512 -co BIGTIFF=IF_SAFER \
  -co NUM_THREADS=ALL_CPUS "$@" "$src" "$dst"
cfg=(--config GDAL_NUM_THREADS ALL_CPUS --config GDAL_TIFF_OVR_BLOCKSIZE 512)
[ -n "$ovr" ] && cfg+=(--config COMPRESS_OVERVIEW "$ovr")
[ -n "$err" ] && cfg+=(--config MAX_Z_ERROR_OVERVIEW "$err")
[ "$ovr" = ZSTD ] && cfg+=(--config PREDICTOR_OVERVIEW 3)
[ -n "$lvl" ] && cfg+=(--config ZSTD_LEVEL_OVERVIEW "$lvl")
gdaladdo -q -r average "${cfg[@]}" "$dst"
SH
codecs="raw zstd:5 zstd:9 lerc:0.01"
for r in $(seq "$ROUNDS"); do
  for c in $codecs; do
    # The same codec and setting on both sides (GDAL's ZSTD_LEVEL default is 9, terracast's 5).
    case $c in
      raw) gco=(-co COMPRESS=NONE) ovr="" err="" lvl="" ;;
      zstd:*) gco=(-co COMPRESS=ZSTD -co PREDICTOR=3 -co ZSTD_LEVEL="${c#zstd:}") ovr=ZSTD err="" lvl="${c#zstd:}" ;;
      lerc:*) gco=(-co COMPRESS=LERC -co MAX_Z_ERROR="${c#lerc:}") ovr=LERC err="${c#lerc:}" lvl="" ;;
    esac
    tcc=$c
    n=${c//[:.]/_}
    rm -rf "$T/s.tcs"
    measure "tc_$n" "$TC" build "$SRC" --codec "$tcc" -o "$T/s.tcs" --quiet
    du -sb "$T/s.tcs" | cut -f1 > "$T/tc_${n}_bytes.txt"
    measure "gdal_$n" bash "$T/gdal.sh" "$SRC" "$T/g.tif" "$ovr" "$err" "$lvl" "${gco[@]}"
    if [ -n "${BASE:-}" ]; then
      bc=$c
      [[ $c == zstd:* ]] && bc=zstd
      rm -rf "$T/b.tcs"
      measure "base_$n" "$BASE" build "$SRC" --codec "$bc" -o "$T/b.tcs" --quiet
      rm -rf "$T/b.tcs"
    fi
    stat -c %s "$T/g.tif" > "$T/gdal_${n}_bytes.txt"
  done
done
levels=$(awk '/^levels/ {print $2}' "$T/s.tcs/manifest.txt" 2>/dev/null || echo '?')
echo "terracast: $levels levels of 512^2 tiles (max pyramid); GDAL: gdal_translate + gdaladdo -r average (overviews to one block)"
echo
echo "| codec | terracast s | GDAL s | GDAL / terracast | terracast peak RSS MiB | GDAL peak RSS MiB | terracast CPU % | GDAL CPU % | terracast MiB | GDAL MiB |${BASE:+ base s | base / terracast |}"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|${BASE:+---:|---:|}"
med() { sort -n | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
for c in $codecs; do
  n=${c//[:.]/_}
  tw=$(awk '{print $1}' "$T/tc_$n.txt" | med) gw=$(awk '{print $1}' "$T/gdal_$n.txt" | med)
  # Peaks: the largest of the rounds (GDAL's: the larger of its two programs).
  tr=$(awk '{print $2}' "$T/tc_$n.txt" | sort -n | tail -1) gr=$(awk '{print $2}' "$T/gdal_$n.txt" | sort -n | tail -1)
  tp=$(awk '{print $3}' "$T/tc_$n.txt" | med) gp=$(awk '{print $3}' "$T/gdal_$n.txt" | med)
  tb=$(cat "$T/tc_${n}_bytes.txt") gb=$(cat "$T/gdal_${n}_bytes.txt")
  bw=""
  [ -n "${BASE:-}" ] && bw=$(awk '{print $1}' "$T/base_$n.txt" | med)
  awk -v c="$c" -v tw="$tw" -v gw="$gw" -v tr="$tr" -v gr="$gr" -v tp="$tp" -v gp="$gp" -v tb="$tb" -v gb="$gb" -v bw="$bw" 'BEGIN {
    printf "| %s | %.2f | %.2f | %.2fx | %d | %d | %d | %d | %.0f | %.0f |", c, tw, gw, gw / tw, tr / 1024, gr / 1024, tp, gp, tb / 1048576, gb / 1048576
    if (bw != "") printf " %.2f | %.2fx |", bw, bw / tw
    printf "\n" }'
done
