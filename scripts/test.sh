#!/usr/bin/env bash
# The whole test suite, from nothing: installs what is missing and builds (scripts/setup.sh),
# runs every test through CTest, then builds and runs the suite again under ASan+UBSan in a
# second build folder, then runs every libFuzzer target for a bounded time (scripts/fuzz.sh).
# .ci/run calls exactly this.
#
#   scripts/test.sh [--no-sanitizers] [--no-fuzz] [--fuzz-seconds N]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
sanitizers=1 fuzz=1 fuzz_seconds=30
while (($#)); do
  case "$1" in
    --no-sanitizers) sanitizers=0 ;;
    --no-fuzz) fuzz=0 ;;
    --fuzz-seconds) fuzz_seconds=$2; shift ;;
    *) echo "test.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done
jobs=$(nproc 2>/dev/null || echo 2)

# Builds quietly; on failure shows the end of the log.
quiet_build() {
  local dir=$1; shift
  if ! cmake --build "$dir" -j "$jobs" "$@" >"$dir/build.log" 2>&1; then
    tail -60 "$dir/build.log" >&2
    echo "test.sh: build in $dir failed (log: $dir/build.log)" >&2
    return 1
  fi
}

bash "$here/scripts/setup.sh"
echo "== tests (Release)"
ctest --test-dir "$here/build" --output-on-failure -j "$jobs"

if ((sanitizers)); then
  echo "== tests under AddressSanitizer + UndefinedBehaviorSanitizer"
  cmake -S "$here" -B "$here/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSPHEREMESH_SANITIZE=address,undefined -DSPHEREMESH_BUILD_GUI=OFF \
    -DSPHEREMESH_BUILD_BENCHMARKS=OFF >/dev/null
  quiet_build "$here/build-asan"
  # The soak tests run 10k steps here instead of 100k: every step costs ten times as much.
  SPHEREMESH_SOAK_STEPS=10000 \
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$here/build-asan" --output-on-failure -j "$jobs" -E install_consumer

  # ThreadSanitizer on what runs on several threads: sampling and assessment (parallelFor) and
  # the editor's live figures (a worker thread, cancelled by newer edits); and the FP-trap
  # test, whose compiler-made trap (tests/test_fp_traps.cpp) showed up in this build first.
  echo "== threaded tests under ThreadSanitizer"
  cmake -S "$here" -B "$here/build-tsan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSPHEREMESH_SANITIZE=thread -DSPHEREMESH_BUILD_GUI=OFF \
    -DSPHEREMESH_BUILD_BENCHMARKS=OFF >/dev/null
  quiet_build "$here/build-tsan" --target test_sampling test_assessment test_editor_script test_fp_traps
  TSAN_OPTIONS=halt_on_error=1 ctest --test-dir "$here/build-tsan" --output-on-failure \
    -j "$jobs" -R '^(Rng|SampleBoundary|SampleTriangleMesh|Assess|EditorFigures|FpTraps)\.'
fi

if ((fuzz)); then
  echo "== fuzzing: each target ${fuzz_seconds}s"
  bash "$here/scripts/fuzz.sh" "$fuzz_seconds"
fi
