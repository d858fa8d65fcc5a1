#!/usr/bin/env bash
# Sanitizer builds, each in its own directory (the main build is never touched).
# docs/RELIABILITY.md.
#   scripts/sanitize.sh [asan] [tsan]     (default: both)
#   asan: build-asan, GCC, -fsanitize=address,undefined, everything but the GUI; runs the
#         whole ctest suite there.
#   tsan: build-tsan, GCC, -fsanitize=thread, only the core and the concurrency test
#         (one Corrector and one C API handle shared by many threads); runs it.
#   SANITIZE_BUILD_PREFIX  where the build dirs go (default: the repository root)
# Suppressions for third-party code (OpenBLAS) are in tests/sanitize/*.supp.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PREFIX=${SANITIZE_BUILD_PREFIX:-$ROOT}
SUPP=$ROOT/tests/sanitize
modes=("$@")
[ ${#modes[@]} -eq 0 ] && modes=(asan tsan)
werror=OFF
if [ "${CI:-}" = "true" ]; then werror=ON; fi

configure() {  # dir flags extra-cmake-args...
  local dir=$1 flags=$2; shift 2
  mkdir -p "$dir"
  # -O1 with line tables only: quicker to build than -O2 -g, still readable stack traces.
  cmake -S "$ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFIELDCAL_BUILD_GUI=OFF \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DFIELDCAL_BUILD_BENCHMARKS=OFF -DFIELDCAL_WARNINGS_AS_ERRORS=$werror \
    -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
    -DCMAKE_EXE_LINKER_FLAGS="$flags" -DCMAKE_SHARED_LINKER_FLAGS="$flags" "$@" \
    > "$dir/configure.log" 2>&1 || { cat "$dir/configure.log" >&2; exit 1; }
}

for mode in "${modes[@]}"; do
  case $mode in
    asan)
      dir=$PREFIX/build-asan
      echo "==> sanitize: ASan + UBSan suite ($dir)"
      # The load test's figures mean nothing under ASan (shadow memory, quarantine): a small
      # count and a loose memory bound here; the real run is in the main build.
      configure "$dir" "-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
        -DFIELDCAL_LOAD_READINGS=100000 -DFIELDCAL_LOAD_MAX_RSS_MIB=2048
      cmake --build "$dir" -j"$(nproc)"
      export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
      export LSAN_OPTIONS="suppressions=$SUPP/lsan.supp:print_suppressions=0"
      export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$SUPP/ubsan.supp"
      # consumer.c_api_installed builds a fresh, uninstrumented C program against the
      # installed (instrumented) library, which ASan refuses to start ("runtime does not
      # come first"); it is a packaging test and runs in the main build. The C API itself
      # runs under ASan here (test_c_api, the hostile-file table, the load test).
      (cd "$dir" && ctest --output-on-failure -j"$(nproc)" --timeout 900 -E '^consumer\.c_api_installed$')
      ;;
    tsan)
      dir=$PREFIX/build-tsan
      echo "==> sanitize: ThreadSanitizer concurrency test ($dir)"
      configure "$dir" "-fsanitize=thread -fno-omit-frame-pointer"
      cmake --build "$dir" -j"$(nproc)" --target fieldcal_concurrency_tests
      TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$SUPP/tsan.supp" \
        "$dir/tests/sanitize/fieldcal_concurrency_tests"
      ;;
    *) echo "usage: $0 [asan] [tsan]" >&2; exit 2 ;;
  esac
done
