#!/usr/bin/env bash
# README command 1: only what the main job needs. Installs the packages that
# build and run `strider` (scripts/install-deps.sh strider), builds the
# `strider` target alone in Release, runs an ES training run of
# BipedalWalker-v3 (a coordinator plus one local worker process per core, one
# status line per generation), then evaluates the trained policy on 100
# held-out episodes; prints each phase's wall-clock time and the total.
#
# The environment may change where and how much (tests/process/quickstart_test.sh):
#   BUILD_DIR           build folder (default build). A new one is configured
#                       with -DSTRIDER_TESTS=OFF; an existing one keeps its
#                       options (so a folder of scripts/test.sh keeps its tests).
#   RUN_DIR             run folder (default runs/walker); when it holds a
#                       checkpoint, the run is resumed (or, if over, evaluated).
#   STRIDER_TRAIN_ARGS  more flags for `strider train` (e.g. --generations 2).
#   EVAL_EPISODES       held-out episodes to evaluate on (default 100).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
RUN=${RUN_DIR:-runs/walker}
read -r -a train_args <<<"${STRIDER_TRAIN_ARGS:-}"

phases=()
times=()
start_all=$EPOCHREALTIME
phase_start=$start_all
# Ends the current phase: its name and wall-clock seconds.
end_phase() {
  local now=$EPOCHREALTIME
  phases+=("$1")
  times+=("$(awk -v a="$phase_start" -v b="$now" 'BEGIN { printf "%.1f", b - a }')")
  phase_start=$now
}
# 73.4 -> "1 min 13 s"; 9.2 -> "9.2 s".
human() {
  awk -v t="$1" 'BEGIN { if (t < 60) printf "%.1f s", t; else printf "%d min %02d s", int(t / 60), int(t) % 60 }'
}

echo "== packages: those that build and run strider (scripts/install-deps.sh strider)"
bash scripts/install-deps.sh strider
end_phase packages

echo "== build: the strider target in Release into $BUILD_DIR"
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  source scripts/offline-sources.sh
  options=(-G Ninja -DCMAKE_BUILD_TYPE=Release "${STRIDER_OFFLINE_CMAKE_ARGS[@]}")
  [ -f "$BUILD_DIR/CMakeCache.txt" ] || options+=(-DSTRIDER_TESTS=OFF)
  cmake -S . -B "$BUILD_DIR" "${options[@]}" >/dev/null
fi
cmake --build "$BUILD_DIR" --target strider -- -j"$(nproc)"
end_phase build

S=$BUILD_DIR/app/strider
if [ -f "$RUN/checkpoints/latest.pb" ]; then
  echo "== train: resuming the run in $RUN (delete it to start over)"
  "$S" train --out "$RUN" --resume
else
  echo "== train: BipedalWalker-v3 with ES into $RUN (about 4 minutes on 2 quiet cores)"
  "$S" train --out "$RUN" "${train_args[@]}"
fi
end_phase train

episodes=${EVAL_EPISODES:-100}
echo "== evaluate: $RUN/checkpoints/latest.pb on $episodes held-out episodes"
"$S" evaluate "$RUN" --episodes "$episodes"
end_phase evaluate

total=$(awk -v a="$start_all" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }')
echo "== wall-clock time of each phase"
for k in "${!phases[@]}"; do
  printf '   %-9s %s\n' "${phases[$k]}" "$(human "${times[$k]}")"
done
printf '   %-9s %s\n' total "$(human "$total")"
