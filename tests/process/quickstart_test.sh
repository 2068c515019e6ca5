#!/usr/bin/env bash
# README command 1, scripts/quickstart.sh, in short: every phase runs on the
# build under test (BUILD_DIR: its `strider` is already built, so the build
# phase has nothing to do), with a 2-generation training run into a
# temporary folder and a 2-episode evaluation; checks that each phase is
# announced, the training ends with what to do next, the evaluation prints
# its score, and the phases' wall-clock times and total are printed.
#
#   bash tests/process/quickstart_test.sh SOURCE_DIR BUILD_DIR
#
# The packages phase is the real one: it fails (names what is missing) where
# the strider set is not installed.
set -euo pipefail
src=$(realpath "$1")
build=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

rc=0
BUILD_DIR=$build RUN_DIR=$work/run EVAL_EPISODES=2 \
  STRIDER_TRAIN_ARGS="--generations 2 --population 8 --eval-every 1 --eval-episodes 1 --quiet" \
  bash "$src/scripts/quickstart.sh" >"$work/out" 2>&1 || rc=$?
fail() {
  cat "$work/out"
  echo "FAIL: $*"
  exit 1
}
[ "$rc" -eq 0 ] || fail "scripts/quickstart.sh exited with $rc (its output above)"
expect() {
  grep -qE -- "$1" "$work/out" || fail "no line matching '$1' in quickstart.sh's output (above)"
}
expect '^== packages: '
expect "^== build: the strider target in Release into $build\$"
expect "^== train: BipedalWalker-v3 with ES into $work/run "
expect "^the run in $work/run finished; what next:\$"
expect "^  [^ ]*app/strider evaluate $work/run/checkpoints/best.pb\$"
expect "^== evaluate: "
expect '^episodes=2 mean=-?[0-9]'
expect '^== wall-clock time of each phase$'
for phase in packages build train evaluate total; do
  expect "^   $phase +[0-9]+(\\.[0-9] s| min [0-9]{2} s)\$"
done
[ -f "$work/run/checkpoints/gen-000002.pb" ] || fail "no checkpoint of generation 2 in $work/run"
# Again: the run is over, so it is resumed (nothing to train) and evaluated.
BUILD_DIR=$build RUN_DIR=$work/run EVAL_EPISODES=2 bash "$src/scripts/quickstart.sh" \
  >"$work/out" 2>&1 || fail "the second quickstart.sh (resume) exited non-zero"
expect "^== train: resuming the run in $work/run "
expect '^episodes=2 mean=-?[0-9]'
echo "quickstart.sh: every phase ran and was timed"
