# Sourced by the A/B benchmark scripts in docs/results/bench-*/run.sh: a
# baseline binary (BEFORE) against a new one (AFTER, default
# build/app/strider), run alternately in one sitting by `one LABEL BINARY
# ARGS...`, each run headed with the load average and the time.
cd "$(dirname "${BASH_SOURCE[0]}")/.."
B=${BEFORE:?path of the strider binary to compare against}
N=${AFTER:-build/app/strider}
one() {
  local label=$1 bin=$2
  shift 2
  echo "=== $label $(basename "$bin") | $(cut -d' ' -f1-3 /proc/loadavg) | $(date +%T)"
  "$bin" "$@" 2>&1 | grep -v '\[info\]\|\[warning\]' | tail -"${TAIL_LINES:-25}"
}
