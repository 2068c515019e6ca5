#!/usr/bin/env bash
# deploy/slurm/strider.sbatch on a real Slurm cluster of its own (munge,
# slurmctld and two slurmd on this host: tests/slurm/local_cluster.sh):
#   1. a short ES run submitted through the batch script on two nodes, one
#      worker task each, with per-run CURVE keys;
#   2. mid-run, the worker step SIGKILLed (scancel --signal=KILL JOB.STEP):
#      the script starts it again while the coordinator runs;
#   3. later, the job requeued (scontrol requeue): the coordinator
#      checkpoints on Slurm's SIGTERM, the job starts again
#      (SLURM_RESTART_COUNT 1) and resumes (--resume) and finishes;
#   4. the final checkpoint is bit-identical (strider inspect: parameters,
#      optimizer, normaliser, counters) to `strider train` with the same
#      flags and seed.
# Exits 77 (CTest: skipped) with the reason where it cannot run (not root, no
# Slurm or munge: scripts/install-deps.sh build installs them).
#
#   bash tests/slurm/slurm_job_test.sh REPO PATH/TO/strider
set -euo pipefail

[ $# -eq 2 ] || {
  echo "usage: $0 REPO PATH/TO/strider" >&2
  exit 2
}
repo=$(cd "$1" && pwd)
binary=$(readlink -f "$2")
[ -x "$binary" ] || {
  echo "FAILED: no strider binary at $2: build it first" >&2
  exit 1
}
tmp=$(mktemp -d /tmp/strider-slurm-test.XXXXXX)
chmod 0711 "$tmp" # munged runs as the munge user
run=$tmp/run
out=$tmp/job.out
# shellcheck source=tests/slurm/local_cluster.sh
source "$repo/tests/slurm/local_cluster.sh"

fail() {
  echo "FAILED: $*" >&2
  for f in "$out" "$run"/logs/*.log "$tmp"/cluster/log/*.log; do
    [ -f "$f" ] && { echo "--- $f"; tail -n 25 "$f"; } >&2
  done
  exit 1
}
cleanup() {
  local rc=$?
  set +e
  slurm_cluster_stop
  rm -rf "$tmp"
  exit "$rc"
}
trap cleanup EXIT

rc=0
slurm_cluster_start "$tmp/cluster" || rc=$?
if [ "$rc" -eq 77 ]; then
  echo "SKIPPED: $slurm_cluster_why"
  exit 77
fi
[ "$rc" -eq 0 ] || fail "the test's Slurm cluster did not start: $slurm_cluster_why"
echo "ok - (${SECONDS} s) a Slurm cluster of two nodes (slurmctld, 2 slurmd, munge) in $tmp/cluster"

# shellcheck source=tests/wait_for.sh
source "$repo/tests/wait_for.sh"
generations_done() { [ -f "$run/metrics.jsonl" ] && wc -l <"$run/metrics.jsonl" || echo 0; }
job_field() { scontrol show job "$job" 2>/dev/null | tr ' ' '\n' | sed -n "s/^$1=//p" | head -n 1; }

# --- 1. Submit ------------------------------------------------------------------
generations=40
flags="--seed 7 --population 16 --generations $generations --eval-every 0"
job=$(STRIDER=$binary STRIDER_RUN=$run STRIDER_ARGS="$flags --quiet" \
  sbatch --parsable --time=00:05:00 --nodes=2 --ntasks-per-node=1 --cpus-per-task=1 \
  --output="$out" "$repo/deploy/slurm/strider.sbatch") || fail "sbatch refused the batch script"
# shellcheck disable=SC2016 # wait_for evaluates it
wait_for '[ "$(generations_done)" -ge 3 ]' 60 ||
  fail "job $job: no 3 generations within 60 s (state $(job_field JobState), $(job_field Reason))"
grep -q "CURVE on: 2 worker key(s) allowed" "$out" || fail "the coordinator did not turn CURVE on for 2 workers"
echo "ok - (${SECONDS} s) job $job runs on $(job_field NodeList) with CURVE (keys in $run/keys)"

# --- 2. The worker step killed ------------------------------------------------
step=$(squeue -s -h -j "$job" -o '%i %j' | awk '$2 == "workers" { print $1 }')
[ -n "$step" ] || fail "no step named workers in job $job: $(squeue -s -h -j "$job" -o '%i %j')"
killed_at=$(generations_done)
scancel --signal=KILL "$step" || fail "scancel --signal=KILL $step failed"
# shellcheck disable=SC2016 # wait_for evaluates it
wait_for 'grep -q "the worker step ended (exit [1-9][0-9]*) while the coordinator runs: starting it again" "$out"' 30 ||
  fail "the batch script did not start the worker step again after it was killed"
# shellcheck disable=SC2016 # wait_for evaluates it
wait_for '[ "$(generations_done)" -ge $((killed_at + 3)) ]' 60 ||
  fail "no 3 more generations within 60 s after the worker step was killed"
echo "ok - (${SECONDS} s) worker step $step SIGKILLed at generation $killed_at; the script started it again"

# --- 3. Requeued: checkpoint, start again, resume -----------------------------
[ "$(generations_done)" -lt $((generations - 5)) ] ||
  fail "the run is too far ($(generations_done) generations) to requeue it mid-run: make it longer"
scontrol requeue "$job" || fail "scontrol requeue $job failed"
# Slurm holds a requeued job back (BeginTime) for a while: start it now.
# shellcheck disable=SC2016 # wait_for evaluates it
wait_for '[ "$(job_field JobState)" = PENDING ]' 30 || fail "job $job is not pending after the requeue"
scontrol update jobid="$job" StartTime=now || fail "cannot start the requeued job now"
# shellcheck disable=SC2016 # wait_for evaluates it
wait_for 'case "$(job_field JobState)" in COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY) true ;; *) false ;; esac' 120 ||
  fail "job $job did not end within 120 s of the requeue (state $(job_field JobState))"
[ "$(job_field JobState)" = COMPLETED ] || fail "job $job ended $(job_field JobState) (exit $(job_field ExitCode))"
[ "$(job_field Restarts)" = 1 ] || fail "job $job restarted $(job_field Restarts) times, not once"
grep -q "stopping at generation [0-9]*: checkpoint written" "$out" ||
  fail "the coordinator did not checkpoint on the requeue's SIGTERM"
stopped_at=$(sed -n 's/.*stopping at generation \([0-9]*\).*/\1/p' "$out" | head -n 1)
grep -q "(start 2).*" "$out" || fail "the batch script did not run a second time"
grep -q "resumed run .* at generation $stopped_at " "$out" ||
  fail "the second start did not resume at generation $stopped_at"
grep -q "finished after generation $generations" "$out" || fail "the run did not finish generation $generations"
echo "ok - (${SECONDS} s) requeued at generation $stopped_at: checkpoint, start 2 resumed, finished"

# --- 4. The same as strider train ----------------------------------------------
# shellcheck disable=SC2086 # $flags are words
"$binary" train $flags --workers 1 --quiet --out "$tmp/reference" >"$tmp/reference.log" 2>&1 ||
  fail "strider train failed: $(tail -n 5 "$tmp/reference.log")"
"$binary" inspect "$run" | grep -v -e '^run_id ' -e '^elapsed_seconds ' >"$tmp/slurm.txt"
"$binary" inspect "$tmp/reference" | grep -v -e '^run_id ' -e '^elapsed_seconds ' >"$tmp/train.txt"
diff "$tmp/slurm.txt" "$tmp/train.txt" >&2 ||
  fail "the Slurm job's run differs from strider train (strider inspect above: Slurm <, train >)"
grep -q "^generation $generations$" "$tmp/slurm.txt" || fail "the final checkpoint is not generation $generations"
echo "ok - (${SECONDS} s) bit-identical to strider train with the same flags (strider inspect)"
echo "SlurmJob: 5 passed, 0 failed"
