#!/usr/bin/env bash
# Builds the engine's test suites (model, dynamics, muscles, collocation, mirror maps) with
# AddressSanitizer and UndefinedBehaviorSanitizer into build-asan/ and runs them. CI runs this
# after scripts/test; the other suites (contact components, CLI, MuJoCo replay, rendering,
# gaits) run there only in the Release build, since a second full build does not fit the CI
# time budget.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/setup
cmake -S . -B build-asan $CMAKE_ARGS -DCMAKE_BUILD_TYPE=Release -DCOLLOCO_SANITIZE=address,undefined \
  -DCOLLOCO_BUILD_BENCHMARKS=OFF >/dev/null
suites=(model dynamics muscle collocation mirror)
targets=()
for s in "${suites[@]}"; do targets+=("${s}_tests"); done
cmake --build build-asan -j "$(nproc)" --target "${targets[@]}"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1
for s in "${suites[@]}"; do
  echo "== ${s}_tests under address,undefined sanitizers"
  /usr/bin/time -f "$s %e s" "build-asan/tests/${s}_tests" --gtest_brief=1
done
