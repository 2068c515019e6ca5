#!/bin/bash
# Issue 28: behaviour and figures unchanged by the settings tables (config
# conversion by reflection, flags from the tables) and the wire's reject kinds
# moved into proto/: main at ca279ae (BEFORE) against main with the change
# (AFTER), alternating, one sitting, the training run paused, a helper's
# builds beside it (out.txt).
#   BEFORE=/path/to/old/strider AFTER=build/app/strider bash docs/results/bench-2026-12-25/run.sh
TAIL_LINES=12
source "$(dirname "$0")/../../../scripts/bench_ab.sh"
for i in 1 2 3; do one coordinator $B bench coordinator --generations 30; one coordinator $N bench coordinator --generations 30; done
for i in 1 2; do
  one cluster-walk $B bench cluster --init-from policies/es_bipedal_walker.pb --generations 6
  one cluster-walk $N bench cluster --init-from policies/es_bipedal_walker.pb --generations 6
done
echo "=== done $(date +%T)"
