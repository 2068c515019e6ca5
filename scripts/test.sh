#!/usr/bin/env bash
# README command 2: installs what is missing (every package set: the tests,
# fuzzers and container tools too), builds the whole tree, runs the whole
# test suite (no tests found is a failure).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh all
# As CI: a new warning fails the build.
STRIDER_WERROR=ON bash scripts/build.sh
# Every fuzz target under libFuzzer + ASan/UBSan for a fixed number of seeded
# runs (clang, its own build folder of only the libraries they need); their
# corpus replays are CTest tests of the build above.
bash scripts/fuzz.sh --ci 20000
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure --no-tests=error -j"$(nproc)" --timeout 600
