#!/usr/bin/env bash
# Issue 15: terracast's CPU backend against POV-Ray 3.7's height_field tracer (Debian's povray),
# same DEM (level 0 of the store, as a 16-bit height field), same view and size, same machine,
# in one run; the GL backend (llvmpipe here, the GPU on the device) beside them. Per view:
# `terracast bench cpu` writes the POV-Ray scene and times both terracast backends (median of
# RUNS casts), then POV-Ray renders the scene RUNS times on every core (+WT<cores>) and its own
# "Trace Time" (parsing and bounding excluded) is taken, the median. Both images are kept in
# OUT_DIR/VIEW/ (tc.png, pov.png) to check that they show the same view.
#   scripts/bench_cpu_vs_povray.sh                # SRTM3, 640x360, 5 runs
#   STORE=... SIZE=1280x720 RUNS=9 scripts/bench_cpu_vs_povray.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
TC=${TC:-build/app/terracast}
STORE=${STORE:-build/test-stores/srtm3.tcs}
SIZE=${SIZE:-640x360}
RUNS=${RUNS:-5}
OUT_DIR=${OUT_DIR:-build/bench-cpu-povray}
if ! command -v povray > /dev/null; then
  sudo=""
  [ "$(id -u)" = 0 ] || sudo=sudo
  $sudo apt-get update -qq && $sudo apt-get install -y -qq povray > /dev/null
fi
cores=$(nproc)
# name | pose (lat,lon,alt,heading,pitch): the tile from above, the coast from the sea, low over the islands.
views=("overview|57.5,11.5,150000,0,-90" "coast|57.3,11.2,3000,45,-20" "islands|57.85,11.75,600,60,-10")
mkdir -p "$OUT_DIR"
echo "terracast $(git rev-parse --short HEAD 2>/dev/null || echo '?'), POV-Ray $(dpkg-query -W -f='${Version}' povray 2>/dev/null || echo "?"), $cores cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)), $SIZE, $RUNS runs each"
echo
echo "| view | terracast cpu ms | terracast gl ms | POV-Ray trace ms | POV-Ray / cpu |"
echo "|---|---:|---:|---:|---:|"
w=${SIZE%x*}
h=${SIZE#*x}
for v in "${views[@]}"; do
  name=${v%%|*}
  pose=${v#*|}
  d="$OUT_DIR/$name"
  rm -rf "$d"
  "$TC" bench cpu "$STORE" --size "$SIZE" --camera "$pose" --repeats "$RUNS" --scene "$d" > "$d.txt"
  "$TC" render "$STORE" --backend cpu --size "$SIZE" --camera "$pose" --quiet -o "$d/tc.png"
  cpu=$(awk -F'|' '/^\| cpu /{gsub(/ /, "", $3); print $3}' "$d.txt")
  gl=$(awk -F'|' '/^\| gl /{gsub(/ /, "", $3); print $3}' "$d.txt")
  pov=()
  for _ in $(seq "$RUNS"); do
    t=$(cd "$d" && povray +Iscene.pov +Opov.png +W"$w" +H"$h" +WT"$cores" -D 2>&1 |
      sed -n 's/.*Trace Time:.*(\([0-9.]*\) seconds).*/\1/p')
    pov+=("$(awk -v s="$t" 'BEGIN{printf "%.1f", s * 1000}')")
  done
  povMs=$(printf '%s\n' "${pov[@]}" | sort -g | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}')
  ratio=$(awk -v p="$povMs" -v c="$cpu" 'BEGIN{printf "%.2f", p / c}')
  echo "| $name | $cpu | $gl | $povMs | ${ratio}x |"
done
echo
echo "POV-Ray / cpu > 1: the CPU backend is faster (issue 15's target: >= 2). Images: $OUT_DIR/VIEW/{tc,pov}.png"
