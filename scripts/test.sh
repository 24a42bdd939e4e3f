#!/usr/bin/env bash
# The whole test suite, from nothing: installs what is missing and builds (scripts/setup.sh),
# runs every test through CTest, then builds and runs the suite again under ASan+UBSan in a
# second build folder. .ci/run calls exactly this.
#
#   scripts/test.sh [--no-sanitizers]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
sanitizers=1
[ "${1:-}" = "--no-sanitizers" ] && sanitizers=0
jobs=$(nproc 2>/dev/null || echo 2)

bash "$here/scripts/setup.sh"
echo "== tests (Release)"
ctest --test-dir "$here/build" --output-on-failure -j "$jobs"

if ((sanitizers)); then
  echo "== tests under AddressSanitizer + UndefinedBehaviorSanitizer"
  cmake -S "$here" -B "$here/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSPHEREMESH_SANITIZE=address,undefined -DSPHEREMESH_BUILD_GUI=OFF \
    -DSPHEREMESH_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$here/build-asan" -j "$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$here/build-asan" --output-on-failure -j "$jobs" -E install_consumer
fi
