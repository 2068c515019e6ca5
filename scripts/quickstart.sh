#!/usr/bin/env bash
# README command 1: installs what is missing, builds in Release, and runs the
# main job: an ES training run of BipedalWalker-v3 (a coordinator plus one
# local worker process per core, one status line per generation), then the
# trained policy's evaluation on 100 held-out episodes.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
S=build/app/strider
RUN=${RUN_DIR:-runs/walker}
if [ -f "$RUN/checkpoints/latest.pb" ]; then
  echo "== resuming the run in $RUN (delete it to start over)"
  $S train --out "$RUN" --resume
else
  echo "== training BipedalWalker-v3 with ES into $RUN (about 4 minutes on 2 cores)"
  $S train --out "$RUN"
fi
echo "== evaluating $RUN/checkpoints/latest.pb on 100 held-out episodes"
$S evaluate "$RUN" --episodes 100
