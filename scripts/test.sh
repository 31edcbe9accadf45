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
# The readers of hostile input under libFuzzer (clang, ASan + UBSan), 15 s each from
# tests/corpus/ (scripts/fuzz.sh; the viewer-script target is not in CI yet: its clang build
# needs the whole viewer).
bash scripts/fuzz.sh --short manifest tile cpt flight goto sidecar
