#!/bin/bash
# Issue 12, point 7: every docs/benchmarks.md figure, a baseline binary against a new one,
# alternating, in one sitting (out.txt: BEFORE = main at dcc4bca, AFTER = main at 2782793).
#   BEFORE=/path/to/old/strider AFTER=build/app/strider bash docs/results/bench-2026-12-18/run.sh
source "$(dirname "$0")/../../../scripts/bench_ab.sh"
for i in 1 2 3 4 5; do one coordinator $B bench coordinator --generations 30; one coordinator $N bench coordinator --generations 30; done
one env $B bench env --seconds 2 --repetitions 5; one env $N bench env --seconds 2 --repetitions 5
one cluster-walk $B bench cluster --init-from policies/es_bipedal_walker.pb --generations 6
one cluster-walk $N bench cluster --init-from policies/es_bipedal_walker.pb --generations 6
one cluster-12 $B bench cluster --generations 12; one cluster-12 $N bench cluster --generations 12
for i in 1 2 3; do one load $B bench load --generations 10; one load $N bench load --generations 10; done
one a3c $B bench a3c --steps 300000 --repetitions 3; one a3c $N bench a3c --steps 300000 --repetitions 3
for p in "--pushers 4" "--pushers 1 --learners 2" "--pushers 4 --learners 2"; do
  one "a3c-server $p" $B bench a3c-server $p; one "a3c-server $p" $N bench a3c-server $p
done
one verify $B bench verify --repetitions 5; one verify $N bench verify --repetitions 5
one hoarders $B bench load --hoarders 1000 --repetitions 5; one hoarders $N bench load --hoarders 1000 --repetitions 5
echo "=== done $(date +%T)"
