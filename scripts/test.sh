#!/usr/bin/env bash
# Set up, build, and run the whole test suite (core, CLI, simulator, GUI under Xvfb), then
# the reliability runs (docs/RELIABILITY.md), each in its own build directory: the suite
# under ASan + UBSan, the ThreadSanitizer concurrency test, the suite in a build without
# LAPACK (scripts/eigen_only.sh), and each fuzzer for
# FUZZ_SECONDS (60 in CI, 10 otherwise). FIELDCAL_SKIP_RELIABILITY=1 skips them.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
echo "==> running the test suite"
cd "$FIELDCAL_BUILD_DIR"
ctest --output-on-failure -j"$(nproc)" --timeout 900
if [ "${FIELDCAL_SKIP_RELIABILITY:-0}" != 1 ]; then
  cd "$FIELDCAL_ROOT"
  ./scripts/sanitize.sh asan tsan
  ./scripts/eigen_only.sh
  if [ "${CI:-}" = "true" ]; then default_fuzz=60; else default_fuzz=10; fi
  FUZZ_SECONDS=${FUZZ_SECONDS:-$default_fuzz} ./scripts/fuzz.sh
fi
