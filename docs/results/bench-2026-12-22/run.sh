#!/bin/bash
# Issue 12: behaviour and figures unchanged by session 8's changes (the house
# clean-up, position-independent libraries for python/, /metrics compiled in,
# the peer limit): main at 72e8789 (BEFORE) against main after the merges
# (AFTER), alternating, one sitting, the training run paused (out.txt).
#   BEFORE=/path/to/old/strider AFTER=build/app/strider bash docs/results/bench-2026-12-22/run.sh
TAIL_LINES=12
source "$(dirname "$0")/../../../scripts/bench_ab.sh"
for i in 1 2 3; do one coordinator $B bench coordinator --generations 30; one coordinator $N bench coordinator --generations 30; done
one env $B bench env --seconds 2 --repetitions 5; one env $N bench env --seconds 2 --repetitions 5
one cluster-walk $B bench cluster --init-from policies/es_bipedal_walker.pb --generations 6
one cluster-walk $N bench cluster --init-from policies/es_bipedal_walker.pb --generations 6
one a3c $B bench a3c --steps 300000 --repetitions 1; one a3c $N bench a3c --steps 300000 --repetitions 1
one "a3c-server --pushers 4" $B bench a3c-server --pushers 4; one "a3c-server --pushers 4" $N bench a3c-server --pushers 4
echo "=== done $(date +%T)"
