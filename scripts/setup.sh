#!/usr/bin/env bash
# Installs what fieldcal needs on Debian 12 (only the missing packages) and builds it.
# Sourced by run.sh and test.sh; safe to run again (incremental).
#   FIELDCAL_BUILD_DIR  build directory (default: build)
#   CI=true             warnings become errors
set -euo pipefail

FIELDCAL_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
FIELDCAL_BUILD_DIR=${FIELDCAL_BUILD_DIR:-$FIELDCAL_ROOT/build}

PACKAGES=(
  build-essential cmake pkg-config python3
  libeigen3-dev nlohmann-json3-dev libopenblas-dev
  qtbase5-dev libvtk9-qt-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev doxygen
  libopenigtlink-dev libexpat1-dev
  xvfb xauth
  clang libclang-rt-14-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "==> installing missing packages: ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" \
    > "${TMPDIR:-/tmp}/fieldcal-apt.log" 2>&1 || {
    echo "apt-get install failed; see ${TMPDIR:-/tmp}/fieldcal-apt.log" >&2
    tail -20 "${TMPDIR:-/tmp}/fieldcal-apt.log" >&2
    exit 1
  }
fi

werror=OFF
if [ "${CI:-}" = "true" ]; then werror=ON; fi
echo "==> configuring ($FIELDCAL_BUILD_DIR)"
mkdir -p "$FIELDCAL_BUILD_DIR"
cmake -S "$FIELDCAL_ROOT" -B "$FIELDCAL_BUILD_DIR" -DCMAKE_BUILD_TYPE=Release \
  -DFIELDCAL_WARNINGS_AS_ERRORS=$werror > "$FIELDCAL_BUILD_DIR/configure.log" 2>&1 || {
  cat "$FIELDCAL_BUILD_DIR/configure.log" >&2
  exit 1
}
echo "==> building"
cmake --build "$FIELDCAL_BUILD_DIR" -j"$(nproc)"
