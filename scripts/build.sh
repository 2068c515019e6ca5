#!/usr/bin/env bash
# Configures and builds strider in Release into build/ (override with BUILD_DIR).
# STRIDER_WERROR=ON makes a warning in strider's own code an error (CI: test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DSTRIDER_WERROR="${STRIDER_WERROR:-OFF}" >/dev/null
cmake --build "$BUILD_DIR" -- -j"$(nproc)"
