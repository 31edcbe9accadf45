#!/usr/bin/env bash
# The test command (README's second command; .ci/run runs exactly this): installs what is
# needed, fetches the real data, builds with warnings as errors, runs every ctest test
# (labels `unit` and `gpu`; the GPU tests run on Mesa llvmpipe through EGL).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
bash scripts/setup.sh
bash scripts/fetch_data.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTC_WERROR=ON
cmake --build build -j "$(nproc)"
ctest --test-dir build --output-on-failure -j 2
# The threaded code (residency, tile loader, builder writers) under ThreadSanitizer (no GPU).
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTC_SANITIZE=thread -DTC_WERROR=ON
cmake --build build-tsan -j "$(nproc)" --target test_clipmap_cache test_pyramid
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" ctest --test-dir build-tsan --output-on-failure -R '^(test_clipmap_cache|test_pyramid)$'
# The unit and GPU tests (and the terracast binary the stores fixture and the CLI tests run) under
# AddressSanitizer + UndefinedBehaviorSanitizer (gcc; halting on the first report, with a stack).
# Reports inside system libraries (Mesa llvmpipe, GDAL, ...) are suppressed by library name in
# tests/sanitizers/ (its README says what and why); nothing of ours is.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTC_SANITIZE=address,undefined -DTC_WERROR=ON
cmake --build build-asan -j "$(nproc)"
SAN="$ROOT/tests/sanitizers"
# Mesa's llvmpipe driver (swrast_dri.so) is unmapped when an EGL display is terminated, and the
# 128 bytes its globals still hold then look leaked from "<unknown module>" (a 20-line EGL program
# shows it; Debian 12's Mesa 22.3.6-1+deb12u2). Preloaded, it stays mapped and reachable: no
# report, and nothing of ours is hidden (tests/sanitizers/lsan.supp says more).
DRI=$(ls /usr/lib/*/dri/swrast_dri.so 2>/dev/null | head -n 1 || true)
LD_PRELOAD="${DRI}" \
ASAN_OPTIONS="verify_asan_link_order=0:halt_on_error=1:abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1" \
LSAN_OPTIONS="suppressions=$SAN/lsan.supp:print_suppressions=0" \
UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$SAN/ubsan.supp" \
  ctest --test-dir build-asan --output-on-failure -j 2 -E '^(test_viewer|test_hostile_numbers)$'
# The two programs that open a GLFW window under Xvfb (Mesa GLX) run without LeakSanitizer: every
# windowed run ends with the same 112 bytes in 2 callocs from a library unloaded before exit
# ("<unknown module>": no suppression can name it); ASan's memory checks and UBSan stay on.
ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=0:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1" \
UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$SAN/ubsan.supp" \
  ctest --test-dir build-asan --output-on-failure -R '^(test_viewer|test_hostile_numbers)$'
# The readers of hostile input under libFuzzer (clang, ASan + UBSan), 15 s each from
# tests/corpus/ (scripts/fuzz.sh): all seven, the viewer's script language included.
bash scripts/fuzz.sh --short
