#!/usr/bin/env bash
# Sets up the dependencies, builds ihi and runs the default test suite (labels unit, integration).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-deps.sh
BUILD=${IHI_BUILD_DIR:-build}
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DIHI_BUILD_TESTS=ON -DIHI_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build "$BUILD" -j "$(nproc)"
cd "$BUILD"
ctest --output-on-failure -j "$(nproc)" -L 'unit|integration' "$@"
