#!/usr/bin/env bash
# README command 1: installs what is missing, builds in Release, runs the main
# job. Until the ES cluster lands, the main job is a demo: the reference's
# heuristic walker on normal and hardcore terrain, each episode's return, and
# the environment's single-thread throughput.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
S=build/app/strider
echo "== heuristic walker, BipedalWalker-v3, seeds 0..9"
$S rollout --policy heuristic --seeds 0:10
echo "== heuristic walker, BipedalWalkerHardcore-v3, seeds 0..9"
$S rollout --policy heuristic --seeds 0:10 --hardcore
echo "== environment throughput"
$S bench env --seconds 1 --repetitions 3
