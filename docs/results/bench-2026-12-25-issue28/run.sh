#!/bin/bash
# Issue 28, the whole second pass of the house: main before it (b637d31, the
# parent of its first commit) as BEFORE against main with all of it (AFTER),
# alternating, one sitting, the training run paused (out.txt).
#   BEFORE=/path/to/b637d31/strider AFTER=build/app/strider bash docs/results/bench-2026-12-25-issue28/run.sh
TAIL_LINES=12
source "$(dirname "$0")/../../../scripts/bench_ab.sh"
for i in 1 2 3; do one coordinator $B bench coordinator --generations 30; one coordinator $N bench coordinator --generations 30; done
for i in 1 2; do
  one cluster-walk $B bench cluster --init-from policies/es_bipedal_walker.pb --generations 6
  one cluster-walk $N bench cluster --init-from policies/es_bipedal_walker.pb --generations 6
done
echo "=== done $(date +%T)"
