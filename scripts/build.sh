#!/usr/bin/env bash
# Configures and builds the whole tree (strider, the tests, benchmarks and
# fuzz corpus replays: STRIDER_TESTS=ON) in Release into build/ (override
# with BUILD_DIR). README command 1 builds the strider target alone
# (scripts/quickstart.sh). STRIDER_WERROR=ON makes a warning in strider's own
# code an error (CI: test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
source scripts/offline-sources.sh
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSTRIDER_TESTS=ON \
      "${STRIDER_OFFLINE_CMAKE_ARGS[@]}" \
      -DSTRIDER_WERROR="${STRIDER_WERROR:-OFF}" >/dev/null
cmake --build "$BUILD_DIR" -- -j"$(nproc)"
