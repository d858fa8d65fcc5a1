#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang (ASan + UBSan, separate build dir) and runs each
# for a bounded time. docs/RELIABILITY.md.
#   FUZZ_SECONDS       seconds per target (default 60)
#   FUZZ_TARGETS       subset, e.g. "snapshot calibration" (default: all four)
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
TARGETS=${FUZZ_TARGETS:-snapshot tracks calibration open}
JOBS=${FUZZ_JOBS:-1}
werror=OFF
if [ "${CI:-}" = "true" ]; then werror=ON; fi

echo "==> fuzz: configuring $BUILD (clang, libFuzzer + ASan + UBSan)"
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g"
CC=clang CXX=clang++ cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFIELDCAL_BUILD_GUI=OFF -DFIELDCAL_BUILD_TESTS=OFF -DFIELDCAL_BUILD_BENCHMARKS=OFF \
  -DFIELDCAL_BUILD_FUZZERS=ON -DFIELDCAL_WARNINGS_AS_ERRORS=$werror \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" > "$BUILD.configure.log" 2>&1 || {
  cat "$BUILD.configure.log" >&2; exit 1; }
targets=()
for t in $TARGETS; do targets+=("fieldcal_fuzz_$t"); done
cmake --build "$BUILD" -j"$(nproc)" --target "${targets[@]}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for t in $TARGETS; do
  corpus="$BUILD/corpus/$t"
  findings="$BUILD/findings/$t"
  mkdir -p "$corpus" "$findings"
  echo "==> fuzz: $t for ${SECONDS_PER}s"
  log="$BUILD/fuzz-$t.log"
  # -rss_limit_mb: the calibration cap (256 MiB) plus the DOM must stay well inside it.
  # -timeout: one input taking over 10 s counts as a hang.
  if ! "$BUILD/tests/fuzz/fieldcal_fuzz_$t" "$corpus" "$ROOT/tests/fuzz/corpus/$t" \
      -max_total_time="$SECONDS_PER" -max_len=65536 -timeout=10 -rss_limit_mb=1024 \
      $([ "$JOBS" -gt 1 ] && echo "-jobs=$JOBS -workers=$JOBS") -print_final_stats=1 \
      -artifact_prefix="$findings/" > "$log" 2>&1; then
    echo "!! fuzz: $t found a problem (log: $log, inputs: $findings/)" >&2
    grep -E "ERROR|SUMMARY|runtime error|Test unit written" "$log" | head -20 >&2 || true
    status=1
  fi
  grep -E "stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb" "$log" \
    | sed 's/^/   /' || tail -3 "$log"
done
exit $status
