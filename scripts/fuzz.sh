#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan+UBSan+libFuzzer) in build-fuzz/ and runs each for
# a bounded time over its committed seed corpus (fuzz/corpus/<target>/). Fails on any crash,
# leak or sanitizer report; the offending input is left in build-fuzz/findings/.
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET]   (default 30)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-30}
build="$here/build-fuzz"
CC=clang CXX=clang++ cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSPHEREMESH_FUZZ=ON -DSPHEREMESH_SANITIZE=address,undefined -DSPHEREMESH_BUILD_GUI=OFF \
  -DSPHEREMESH_BUILD_TESTS=OFF -DSPHEREMESH_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" >/dev/null
mkdir -p "$build/findings"
status=0
for exe in "$build"/fuzz/fuzz_*; do
  [ -x "$exe" ] || continue
  name=$(basename "$exe")
  corpus="$here/fuzz/corpus/${name#fuzz_}"
  work="$build/corpus/$name"
  mkdir -p "$work"
  seeds=()
  [ -d "$corpus" ] && seeds=("$corpus")
  if "$exe" "$work" "${seeds[@]}" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 \
      -timeout=10 -artifact_prefix="$build/findings/$name-" -print_final_stats=0 \
      >"$build/$name.log" 2>&1; then
    echo "fuzz: $name: ok ($(grep -c . "$build/$name.log" >/dev/null; grep -oE 'stat::number_of_executed_units: [0-9]+' "$build/$name.log" || grep -oE '#[0-9]+' "$build/$name.log" | tail -1) runs in ${seconds}s)"
  else
    echo "fuzz: $name: FAILED, see $build/$name.log and $build/findings/" >&2
    tail -30 "$build/$name.log" >&2
    status=1
  fi
done
exit $status
