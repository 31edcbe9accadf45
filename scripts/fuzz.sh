#!/usr/bin/env bash
# Fuzzes the readers of hostile input with libFuzzer (clang; ASan + UBSan, halting on the first
# report): the store manifest, the tile reader, CPT colour tables, flight CSVs, screenshot
# sidecars, viewer scripts and goto positions (tests/fuzz/fuzz_<target>.cpp), each seeded from
# tests/corpus/<target>/. Prints target / executions / seconds / findings; exits 1 on any finding.
#
#   scripts/fuzz.sh                 10 M executions per target (-runs)
#   scripts/fuzz.sh --runs N        N executions per target
#   scripts/fuzz.sh --short         CI: 15 s per target (under 2 min for the seven)
#   scripts/fuzz.sh --jobs J        J fuzzing processes per target (-fork=J; executions summed)
#   scripts/fuzz.sh --max-time S   also stop each target after S seconds (-max_total_time)
#   scripts/fuzz.sh --bin DIR       run prebuilt fuzz_* binaries from DIR (no build; e.g. on the device)
#   scripts/fuzz.sh ... TARGET...   only these targets
#
# Builds in build-fuzz/ (clang++, -DTC_FUZZ=ON). What the fuzzer learns stays in
# build-fuzz/corpus/<target>/ (tests/corpus/ is only read); findings land in
# build-fuzz/findings/<target>/ (crash-*, oom-*, timeout-*, leak-*): minimise one with
# `build-fuzz/tests/fuzz/fuzz_T -minimize_crash=1 -runs=100000 FILE`, fix it, and copy it into
# tests/corpus/<target>/, where the fuzz_corpus_<target> ctests replay it in every build.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
ALL=(manifest tile cpt flight sidecar script goto codec)
runs=10000000 short=0 jobs=1 bin="" maxtime="" targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --short) short=1 ;;
    --runs) runs="$2"; shift ;;
    --jobs) jobs="$2"; shift ;;
    --bin) bin="$2"; shift ;;
    --max-time) maxtime="$2"; shift ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) targets+=("$1") ;;
  esac
  shift
done
[ "${#targets[@]}" -gt 0 ] || targets=("${ALL[@]}")
for t in "${targets[@]}"; do
  [[ " ${ALL[*]} " == *" $t "* ]] || { echo "fuzz.sh: unknown target '$t' (${ALL[*]})" >&2; exit 2; }
done

if [ -z "$bin" ]; then
  command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (Debian: apt-get install clang)" >&2; exit 2; }
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DTC_FUZZ=ON \
        "${launcher[@]}" >/dev/null
  cmake --build build-fuzz -j "$(nproc)" --target "${targets[@]/#/fuzz_}"
  bin=build-fuzz/tests/fuzz
fi

# The tile and script targets write small stores into TMPDIR: in memory where there is /dev/shm
# (3-4 times the executions a second of a disk).
[ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ] && export TMPDIR=/dev/shm
# LeakSanitizer on (a leak is a finding); UBSan halts and prints a stack.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
work=build-fuzz
mkdir -p "$work"
rows=() total=0
for t in "${targets[@]}"; do
  mkdir -p "$work/corpus/$t" "$work/findings/$t"
  limit=(-runs="$runs")
  [ "$short" = 1 ] && limit=(-max_total_time=15)
  par=()
  [ "$jobs" -gt 1 ] && par=(-fork="$jobs" -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1)
  [ -n "$maxtime" ] && [ "$short" = 0 ] && limit+=(-max_total_time="$maxtime")
  log="$work/findings/$t.log"
  before=$(find "$work/findings/$t" -type f | wc -l)
  start=$(date +%s.%N)
  set +e
  "$bin/fuzz_$t" "${limit[@]}" "${par[@]}" -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10 -max_len=8192 \
    -print_final_stats=1 -artifact_prefix="$work/findings/$t/" "$work/corpus/$t" "tests/corpus/$t" >"$log" 2>&1
  rc=$?
  set -e
  secs=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
  # Executions: the final stats (one process), or the fork mode's last status line (summed).
  execs=$(grep -oP 'stat::number_of_executed_units:\s*\K[0-9]+' "$log" | tail -1 || true)
  [ -n "$execs" ] || execs=$(grep -oP '^#\K[0-9]+(?=[:\s])' "$log" | tail -1 || true)
  [ -n "$execs" ] || execs=0
  found=$(( $(find "$work/findings/$t" -type f | wc -l) - before ))
  [ "$rc" != 0 ] && [ "$found" = 0 ] && found=1  # a finding libFuzzer could not write out
  total=$((total + found))
  rows+=("$(printf '%-9s %12s %9.1f %9s' "$t" "$execs" "$secs" "$found")")
  [ "$found" != 0 ] && echo "fuzz.sh: $t: $found finding(s) in $work/findings/$t/ (log $log)" >&2
done
printf '%-9s %12s %9s %9s\n' target executions seconds findings
printf '%s\n' "${rows[@]}"
[ "$total" = 0 ] || exit 1
