#!/usr/bin/env bash
# The manifests' entry point (deploy/k8s/base/strider-entry.sh) with the real
# strider, as the kubelet starts it: each $(VAR) of the args arrives as one
# argument, empty ones included.
#   1. strider's exit codes pass through, and those of bad flags and a bad
#      configuration are in the Job's podFailurePolicy FailJob list; the
#      example overlay's configuration file is valid;
#   2. a coordinator and a worker, each through the entry point, their
#      liveness probes (`strider health`) passing on the --health-file the
#      entry point gives them from STRIDER_HEALTH_FILE; SIGTERM to
#      the coordinator mid-run: it checkpoints and the entry point exits 143
#      (a Job then starts a new pod, not "complete");
#   3. the same command again (a new pod): the entry point adds --resume, the
#      run resumes where it stopped and finishes (exit 0), the worker leaves
#      on BYE (exit 0), and the final checkpoint is bit-identical
#      (strider inspect) to `strider train` with the same flags.
#
#   bash tests/k8s/entry_test.sh REPO PATH/TO/strider
set -euo pipefail

fail() {
  echo "FAILED: $*" >&2
  for f in "$tmp"/*.log; do
    [ -f "$f" ] && { echo "--- $f"; tail -n 15 "$f"; } >&2
  done
  exit 1
}
[ $# -eq 2 ] || {
  echo "usage: $0 REPO PATH/TO/strider" >&2
  exit 2
}
repo=$(cd "$1" && pwd)
binary=$(readlink -f "$2")
entry=$repo/deploy/k8s/base/strider-entry.sh
job=$repo/deploy/k8s/base/coordinator-job.yaml
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT
mkdir "$tmp/bin"
ln -s "$binary" "$tmp/bin/strider" # the image has strider on its PATH
export PATH=$tmp/bin:$PATH

# shellcheck source=tests/wait_for.sh
source "$repo/tests/wait_for.sh"
# Waits (at most $2 s) for background process $1; its exit code in $rc.
wait_exit() {
  local deadline=$((SECONDS + $2))
  while kill -0 "$1" 2>/dev/null; do
    [ $SECONDS -lt $deadline ] || return 1
    sleep 0.05
  done
  rc=0
  wait "$1" || rc=$?
}

# --- 1. Exit codes ------------------------------------------------------------
fail_job=" $(sed -n 's/^ *values: \[\(.*\)\]$/\1/p' "$job" | tr -d ,) "
[ "$fail_job" != "  " ] || fail "no FailJob exit codes (values: [...]) in $job"
rc=0
sh "$entry" >"$tmp/none.log" 2>&1 || rc=$?
[ "$rc" -eq 2 ] || fail "no arguments: exit $rc, not 2"
rc=0
sh "$entry" coordinator "--out $tmp/flags --no-such-flag" "" >"$tmp/flags.log" 2>&1 || rc=$?
[ "$rc" -ne 0 ] || fail "an unknown flag: exit 0"
[[ "$fail_job" == *" $rc "* ]] || fail "an unknown flag exits $rc, which the Job would retry (FailJob:$fail_job)"
rc=0
sh "$entry" coordinator "--out $tmp/config --population 3" >"$tmp/config.log" 2>&1 || rc=$?
[ "$rc" -ne 0 ] || fail "an odd population: exit 0"
[[ "$fail_job" == *" $rc "* ]] || fail "a bad configuration exits $rc, which the Job would retry (FailJob:$fail_job)"
echo "ok - (${SECONDS} s) exit codes pass through; bad flags and configurations fail the Job at once"
# The example overlay's configuration file is one strider takes.
rc=0
sh "$entry" coordinator --bind 'tcp://127.0.0.1:*' --out "$tmp/example" \
  "--config $repo/deploy/k8s/overlays/example/walker.toml --generations 0 --quiet" \
  >"$tmp/example.log" 2>&1 || rc=$?
[ "$rc" -eq 0 ] || fail "strider refuses deploy/k8s/overlays/example/walker.toml (exit $rc)"

# --- 2. A stop mid-run ---------------------------------------------------------
run=$tmp/run
flags="--seed 7 --population 16 --generations 30 --eval-every 0"
# As the kubelet passes them: "$(STRIDER_SECURITY)" empty, "$(STRIDER_ARGS)" one word.
coordinator_args=(coordinator --bind 'tcp://127.0.0.1:*' --out "$run" "" "$flags --quiet")
STRIDER_HEALTH_FILE=$tmp/coordinator.health sh "$entry" "${coordinator_args[@]}" >"$tmp/coordinator-1.log" 2>&1 &
coordinator=$!
pids+=("$coordinator")
# shellcheck disable=SC2016 # wait_for evaluates it
wait_for '[ -s "$run/endpoint" ]' 30 0.05 || fail "the coordinator wrote no $run/endpoint (the readiness probe's file)"
endpoint=$(cat "$run/endpoint")
STRIDER_HEALTH_FILE=$tmp/worker.health sh "$entry" worker "--connect $endpoint" "--threads 1" "" >"$tmp/worker.log" 2>&1 &
worker=$!
pids+=("$worker")
# The livenessProbe's command, on the files the entry point asked for.
# shellcheck disable=SC2016 # wait_for evaluates it
wait_for '[ -s "$tmp/worker.health" ] && [ -s "$tmp/coordinator.health" ]' 30 0.05 ||
  fail "no health files: the entry point did not pass STRIDER_HEALTH_FILE as --health-file"
strider health "$tmp/coordinator.health" --max-age 5 >"$tmp/probe.log" 2>&1 ||
  fail "the coordinator's liveness probe failed: $(cat "$tmp/probe.log")"
strider health "$tmp/worker.health" --max-age 5 >"$tmp/probe.log" 2>&1 ||
  fail "the worker's liveness probe failed: $(cat "$tmp/probe.log")"
# shellcheck disable=SC2016 # wait_for evaluates it
wait_for '[ -f "$run/metrics.jsonl" ] && [ "$(wc -l <"$run/metrics.jsonl")" -ge 2 ]' 60 0.05 ||
  fail "no 2 generations within 60 s"
kill -TERM "$coordinator"
wait_exit "$coordinator" 30 || fail "the coordinator did not stop within 30 s of SIGTERM"
grep -q "stopping at generation" "$tmp/coordinator-1.log" ||
  fail "the coordinator did not checkpoint on SIGTERM (did the run end first? make it longer)"
[ "$rc" -eq 143 ] || fail "stopped by SIGTERM: the entry point exited $rc, not 143"
[ -f "$run/checkpoints/latest.pb" ] || fail "no checkpoint after the stop"
stopped_at=$(sed -n 's/.*stopping at generation \([0-9]*\).*/\1/p' "$tmp/coordinator-1.log")
echo "ok - (${SECONDS} s) liveness probes pass; SIGTERM at generation $stopped_at: checkpoint, exit 143"

# --- 3. The same command again: it resumes --------------------------------------
# (the port of the first start: the worker still connects there)
coordinator_args[2]=$endpoint
sh "$entry" "${coordinator_args[@]}" >"$tmp/coordinator-2.log" 2>&1 &
coordinator=$!
pids+=("$coordinator")
wait_exit "$coordinator" 240 || fail "the resumed run did not end within 240 s"
[ "$rc" -eq 0 ] || fail "the resumed run exited $rc"
grep -q "resuming the run (--resume)" "$tmp/coordinator-2.log" || fail "the entry point did not add --resume"
grep -q "resumed run .* at generation $stopped_at " "$tmp/coordinator-2.log" ||
  fail "strider did not resume at generation $stopped_at"
wait_exit "$worker" 30 || fail "the worker did not leave within 30 s of the run's end"
[ "$rc" -eq 0 ] || fail "the worker exited $rc after the run's end"
echo "ok - (${SECONDS} s) the same command resumed at generation $stopped_at and finished; the worker left"

# shellcheck disable=SC2086 # $flags are words
strider train $flags --workers 1 --quiet --out "$tmp/reference" >"$tmp/reference.log" 2>&1 ||
  fail "strider train failed"
strider inspect "$run" | grep -v -e '^run_id ' -e '^elapsed_seconds ' >"$tmp/entry.txt"
strider inspect "$tmp/reference" | grep -v -e '^run_id ' -e '^elapsed_seconds ' >"$tmp/train.txt"
diff "$tmp/entry.txt" "$tmp/train.txt" >&2 ||
  fail "the stopped and resumed run differs from strider train (strider inspect above)"
grep -q '^generation 30$' "$tmp/entry.txt" || fail "the final checkpoint is not generation 30: $(head -3 "$tmp/entry.txt")"
echo "ok - (${SECONDS} s) bit-identical to strider train with the same flags"
echo "K8sEntry: 4 passed, 0 failed"
