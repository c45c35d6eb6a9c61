#!/usr/bin/env bash
# Sets up the dependencies, builds ihi and runs the main job: the Terry Fox 1:21.8 model straight
# ahead at 0.3 m/s in 40 mm, 31.5 kPa level ice, written to out/straight_v030.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-deps.sh
BUILD=${IHI_BUILD_DIR:-build}
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD" -j "$(nproc)" --target ihi_cli >/dev/null
"$BUILD/cli/ihi" run validation/terry_fox/straight_v030.toml -o out/straight_v030 "$@"
