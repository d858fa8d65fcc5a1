#!/usr/bin/env bash
# Set up, build, and run the whole test suite (core, CLI, simulator, GUI under Xvfb).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
echo "==> running the test suite"
cd "$FIELDCAL_BUILD_DIR"
ctest --output-on-failure -j"$(nproc)" --timeout 900
