# shellcheck shell=bash
# Sourced by the shell tests (tests/k8s/entry_test.sh, tests/slurm/slurm_job_test.sh).
# wait_for CMD SECONDS [POLL]: evaluates CMD every POLL seconds (default 0.1)
# until it succeeds; fails (returns 1) once SECONDS have passed.
wait_for() {
  local deadline=$((SECONDS + $2))
  until eval "$1"; do
    [ $SECONDS -lt $deadline ] || return 1
    sleep "${3:-0.1}"
  done
}
