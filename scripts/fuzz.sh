#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang (ASan + UBSan, separate build dir) and runs each
# for a bounded time. docs/RELIABILITY.md.
#   FUZZ_SECONDS       seconds per target (default 60)
#   FUZZ_TARGETS       subset, e.g. "snapshot calibration" (default: all five)
#   FUZZ_BUILD_DIR     build directory (default: build-fuzz)
#   FUZZ_JOBS          parallel fuzzing jobs per target (default 1)
# A finding is written to $FUZZ_BUILD_DIR/findings/<target>/ and fails the script; copy it
# to tests/fuzz/regressions/<target>/ once fixed. New coverage-increasing inputs go to
# $FUZZ_BUILD_DIR/corpus/<target>/ (kept between runs; the seeds in tests/fuzz/corpus stay
# read-only).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${FUZZ_BUILD_DIR:-$ROOT/build-fuzz}
SECONDS_PER=${FUZZ_SECONDS:-60}
TARGETS=${FUZZ_TARGETS:-snapshot tracks calibration calibration_numbers open}
JOBS=${FUZZ_JOBS:-1}
werror=OFF
if [ "${CI:-}" = "true" ]; then werror=ON; fi

echo "==> fuzz: configuring $BUILD (clang, libFuzzer + ASan + UBSan)"
mkdir -p "$BUILD"
# -Wno-pass-failed: with coverage and ASan instrumentation clang cannot vectorise the
# corrector's `omp simd` loop and says so; that is the instrumentation, not the code.
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -Wno-pass-failed"
CC=clang CXX=clang++ cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFIELDCAL_BUILD_GUI=OFF -DFIELDCAL_BUILD_TESTS=OFF -DFIELDCAL_BUILD_BENCHMARKS=OFF \
  -DFIELDCAL_BUILD_FUZZERS=ON -DFIELDCAL_WARNINGS_AS_ERRORS=$werror \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" > "$BUILD/configure.log" 2>&1 || {
  cat "$BUILD/configure.log" >&2; exit 1; }
targets=()
for t in $TARGETS; do targets+=("fieldcal_fuzz_$t"); done
cmake --build "$BUILD" -j"$(nproc)" --target "${targets[@]}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# One fuzzer per core at a time (FUZZ_PARALLEL, default nproc); each for FUZZ_SECONDS.
PARALLEL=${FUZZ_PARALLEL:-$(nproc)}
run_one() {  # target
  local t=$1 corpus="$BUILD/corpus/$1" findings="$BUILD/findings/$1" log="$BUILD/fuzz-$1.log"
  mkdir -p "$corpus" "$findings"
  # Seeds and past findings are read first; new inputs go to the first (writable) dir.
  # -timeout: one input taking over 10 s counts as a hang. -rss_limit_mb: the loader
  # may hold a capped file plus its tree, far below this.
  "$BUILD/tests/fuzz/fieldcal_fuzz_$t" "$corpus" "$ROOT/tests/fuzz/corpus/$t" \
    "$ROOT/tests/fuzz/regressions/$t" \
    -max_total_time="$SECONDS_PER" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    $([ "$JOBS" -gt 1 ] && echo "-jobs=$JOBS -workers=$JOBS") -print_final_stats=1 \
    -artifact_prefix="$findings/" > "$log" 2>&1
}
echo "==> fuzz: $TARGETS for ${SECONDS_PER}s each, $PARALLEL at a time"
pids=() names=()
for t in $TARGETS; do
  while [ "$(jobs -rp | wc -l)" -ge "$PARALLEL" ]; do sleep 1; done
  run_one "$t" & pids+=($!) names+=("$t")
done
status=0
for i in "${!pids[@]}"; do
  t=${names[$i]} log="$BUILD/fuzz-${names[$i]}.log"
  if wait "${pids[$i]}"; then
    echo "   $t: no findings"
  else
    echo "!! fuzz: $t found a problem (log: $log, inputs: $BUILD/findings/$t/)" >&2
    grep -E "ERROR|SUMMARY|runtime error|Test unit written" "$log" | head -20 >&2 || true
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb" "$log" \
    | sed 's/^/     /' || tail -3 "$log"
done
exit $status
