#!/usr/bin/env bash
# The build without LAPACK (-DFIELDCAL_USE_LAPACK=OFF): what a machine without an
# optimised LAPACK gets, every fit solved by Eigen alone (model/saddle_solver.h). Builds
# everything but the GUI in build-eigen, checks that libfieldcal links no LAPACK or BLAS,
# and runs the test suite there.
#   EIGEN_BUILD_DIR   where the build goes (default: build-eigen in the repository root)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dir=${EIGEN_BUILD_DIR:-$ROOT/build-eigen}
werror=OFF
if [ "${CI:-}" = "true" ]; then werror=ON; fi
echo "==> Eigen-only build, no LAPACK ($dir)"
mkdir -p "$dir"
cmake -S "$ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DFIELDCAL_USE_LAPACK=OFF \
  -DFIELDCAL_BUILD_GUI=OFF -DFIELDCAL_BUILD_BENCHMARKS=OFF -DFIELDCAL_WARNINGS_AS_ERRORS=$werror \
  > "$dir/configure.log" 2>&1 || { cat "$dir/configure.log" >&2; exit 1; }
cmake --build "$dir" -j"$(nproc)"
lib=$(find "$dir/core" -name 'libfieldcal.so.*' -type f | head -1)
if ldd "$lib" | grep -Ei 'lapack|blas'; then
  echo "eigen_only: $lib links a LAPACK/BLAS although FIELDCAL_USE_LAPACK=OFF" >&2
  exit 1
fi
(cd "$dir" && ctest --output-on-failure -j"$(nproc)" --timeout 900)
