#!/usr/bin/env bash
# A strider run as one Slurm batch job (docs/slurm.md):
#
#   STRIDER_ARGS="--config walker.toml --seed 3" sbatch deploy/slurm/strider.sbatch
#   STRIDER_ALGO=a3c STRIDER_ARGS="--total-steps 2000000" sbatch deploy/slurm/strider.sbatch
#
# Steps of the job:
#   1. per-run CURVE keys in the run folder (strider keygen, once): the
#      coordinator's, and one for each worker task, the workers' public keys
#      allowlisted (keys/workers/ is the coordinator's --curve-allow);
#   2. the coordinator (ES) or parameter server (A3C) as a step of one task
#      on the first node, bound to any free port on all interfaces; the port
#      from the endpoint file it writes into the run folder, the host from
#      Slurm (the first node's NodeAddr), so nothing is fixed in advance;
#   3. the workers as one step over all of the job's tasks, --threads from
#      SLURM_CPUS_PER_TASK; when that step ends early (a node lost, a worker
#      killed, `scancel` of the step) while the coordinator runs, it is
#      started again: the run stays bit-identical whatever its workers do;
#   4. a stop (the time limit, scancel, a requeue, preemption: Slurm's
#      SIGTERM) makes the coordinator write a checkpoint; the job starts
#      again after a requeue (--requeue, SLURM_RESTART_COUNT) or by
#      submitting the same command: the run folder holds
#      checkpoints/latest.pb, so the coordinator is started with --resume.
#
# Variables (all optional; sbatch passes the submitting shell's environment):
#   STRIDER              the strider binary (default: strider on PATH)
#   STRIDER_ALGO         es (default) or a3c
#   STRIDER_ARGS         the coordinator's run flags (--config, --seed, ...)
#   STRIDER_WORKER_ARGS  more flags for every worker
#   STRIDER_RUN          the run folder, on a file system all nodes share
#                        (default: SUBMIT_DIR/runs/JOB_NAME)
#   STRIDER_PORT         the coordinator's port (default: any free one)
#   STRIDER_HOST         the address workers connect to (default: the first
#                        node's NodeAddr from scontrol)
#   STRIDER_CURVE        1 (default): CURVE with per-run keys; 0: plain TCP
#                        (--insecure: only on a network you trust)
#   STRIDER_WORKER_RESTARTS  how many times the worker step is started
#                        again while the coordinator runs (default 20)
#
#SBATCH --job-name=strider
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=strider-%j.out
set -euo pipefail

log() { echo "strider.sbatch $(date -u +%FT%TZ): $*"; }
die() {
  log "error: $*" >&2
  exit 1
}

[ -n "${SLURM_JOB_ID:-}" ] || die "not inside a Slurm job: submit this script with sbatch"
strider=${STRIDER:-strider}
command -v "$strider" >/dev/null ||
  die "no strider binary '$strider' on the nodes: set STRIDER=/path/to/strider or put it on PATH"
strider=$(command -v "$strider")
algo=${STRIDER_ALGO:-es}
case "$algo" in
es) server="coordinator" ;;
a3c) server="parameter server" ;;
*) die "STRIDER_ALGO=$algo: use es or a3c" ;;
esac
run=${STRIDER_RUN:-${SLURM_SUBMIT_DIR:-$PWD}/runs/${SLURM_JOB_NAME:-strider}}
ntasks=${SLURM_NTASKS:-1}
cpus=${SLURM_CPUS_PER_TASK:-1}
restarts_allowed=${STRIDER_WORKER_RESTARTS:-20}
mkdir -p "$run/keys/workers" "$run/logs" || die "cannot make the run folder $run"
run=$(cd "$run" && pwd)
log "job $SLURM_JOB_ID (start $((${SLURM_RESTART_COUNT:-0} + 1))): $algo, $ntasks worker task(s)" \
  "of $cpus CPU(s) on $SLURM_JOB_NODELIST; run folder $run"

# --- 1. Keys: made once per run, kept over requeues ---------------------------
security=()
worker_security=()
if [ "${STRIDER_CURVE:-1}" = 1 ]; then
  keys=$run/keys
  [ -f "$keys/coordinator.key" ] || "$strider" keygen --out "$keys/coordinator" >/dev/null ||
    die "strider keygen failed for $keys/coordinator"
  for ((i = 0; i < ntasks; i++)); do
    [ -f "$keys/workers/worker-$i.key" ] || "$strider" keygen --out "$keys/workers/worker-$i" >/dev/null ||
      die "strider keygen failed for $keys/workers/worker-$i"
  done
  security=(--curve-secret "$keys/coordinator.key" --curve-allow "$keys/workers")
  worker_security=(--curve-server-key "$keys/coordinator.pub")
else
  log "STRIDER_CURVE=$STRIDER_CURVE: no CURVE, plain TCP (--insecure)"
  security=(--insecure)
fi

# --- 2. The coordinator: first node, any port ---------------------------------
first=$(scontrol show hostnames "$SLURM_JOB_NODELIST" | head -n 1)
host=${STRIDER_HOST:-$(scontrol show node -o "$first" | sed -n 's/.* NodeAddr=\([^ ]*\).*/\1/p')}
host=${host:-$first}
resume=()
if [ -e "$run/checkpoints/latest.pb" ]; then
  log "$run holds checkpoints/latest.pb: resuming the run (--resume)"
  resume=(--resume)
fi
rm -f "$run/endpoint"
# shellcheck disable=SC2086 # STRIDER_ARGS are words
srun --overlap --nodes=1 --ntasks=1 --cpus-per-task=1 --nodelist="$first" --job-name=coordinator \
  --kill-on-bad-exit=0 "$strider" coordinator --algo "$algo" --bind "tcp://0.0.0.0:${STRIDER_PORT:-*}" \
  --out "$run" "${security[@]}" ${STRIDER_ARGS:-} "${resume[@]}" &
coordinator=$!

stopped=0
trap 'stopped=1; kill -TERM "$coordinator" 2>/dev/null || true' TERM INT
until [ -s "$run/endpoint" ]; do
  kill -0 "$coordinator" 2>/dev/null || break
  sleep 0.2
done
if [ ! -s "$run/endpoint" ]; then
  rc=0
  wait "$coordinator" || rc=$?
  die "the $server stopped (exit $rc) before it listened: its log is above"
fi
port=$(sed -n 's/.*:\([0-9]*\)$/\1/p' "$run/endpoint")
endpoint=tcp://$host:$port
log "$server on $first, listening on $(cat "$run/endpoint"); workers connect to $endpoint"

# --- 3. The workers: every task, started again if the step ends early ---------
workers() {
  local start=0 rc
  while kill -0 "$coordinator" 2>/dev/null; do
    start=$((start + 1))
    rc=0
    # Each task takes its own key by its rank (SLURM_PROCID).
    # shellcheck disable=SC2016,SC2086 # expanded by the task's shell; words
    srun --exact --ntasks="$ntasks" --cpus-per-task="$cpus" --job-name=workers --kill-on-bad-exit=0 \
      --output="$run/logs/worker-%t.log" --open-mode=append \
      bash -c 'key=(); [ -z "$2" ] || key=(--curve-secret "$2/worker-$SLURM_PROCID.key")
               exec "$1" worker --algo "$3" --connect "$4" --threads "$5" \
                 --name "${SLURMD_NODENAME:-$(hostname)}.$SLURM_PROCID" "${key[@]}" "${@:6}"' \
      worker "$strider" "${keys:+$keys/workers}" "$algo" "$endpoint" "$cpus" \
      "${worker_security[@]}" ${STRIDER_WORKER_ARGS:-} || rc=$?
    [ "$rc" -ne 0 ] || return 0 # they left on the coordinator's BYE: the run is over
    kill -0 "$coordinator" 2>/dev/null || return 0
    if [ "$start" -gt "$restarts_allowed" ]; then
      log "error: the worker step ended $start times (last exit $rc): no more restarts" \
        "(STRIDER_WORKER_RESTARTS=$restarts_allowed); see $run/logs/" >&2
      return 1
    fi
    log "the worker step ended (exit $rc) while the $server runs: starting it again"
    sleep 1
  done
}
workers &
worker_loop=$!

# --- 4. The end: finished, or stopped with a checkpoint -----------------------
rc=0
wait "$coordinator" || rc=$?
if [ "$stopped" = 1 ]; then
  # The signal ended the first wait; this one waits for the checkpoint.
  again=0
  wait "$coordinator" || again=$?
  [ "$again" = 127 ] || rc=$again
fi
if [ "$stopped" = 1 ] || [ "$rc" -ne 0 ]; then
  kill -TERM "$worker_loop" 2>/dev/null || true
  if [ "$rc" -eq 0 ]; then
    log "stopped by a signal after a checkpoint; the run resumes when the job is requeued, or" \
      "submit the same command again (same STRIDER_RUN)"
    exit 143
  fi
  log "error: the $server exited $rc; its log is above" >&2
  exit "$rc"
fi
# The workers leave on the coordinator's BYE; not so after a stop that came
# to the coordinator's step alone (scancel --signal=TERM JOBID.STEP): they
# would wait for a resume until the time limit.
for ((i = 0; i < 300; i++)); do
  kill -0 "$worker_loop" 2>/dev/null || break
  sleep 0.1
done
if kill -0 "$worker_loop" 2>/dev/null; then
  log "the workers did not leave within 30 s of the $server's end: ending their step"
  kill -TERM "$worker_loop" 2>/dev/null || true
  for step in $(squeue -s -h -j "$SLURM_JOB_ID" -o '%i %j' | awk '$2 == "workers" { print $1 }'); do
    scancel "$step" 2>/dev/null || true
  done
fi
log "the $server ended (exit 0): $run"
