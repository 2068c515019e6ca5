#!/usr/bin/env bash
# shellcheck disable=SC2034 # slurm_cluster_why: read by the scripts that source this one
# A throwaway Slurm cluster on this host, for tests: munged, slurmctld and two
# slurmd (nodes n1 and n2, 2 CPUs each, both on 127.0.0.1), every file in one
# folder. Sourced, not run:
#
#   source tests/slurm/local_cluster.sh
#   slurm_cluster_start DIR      # as root; exports SLURM_CONF; returns 77
#                                # (with the reason in $slurm_cluster_why)
#                                # where it cannot run here, 1 if it fails
#   ... sbatch / srun / squeue ...
#   slurm_cluster_stop           # cancels the jobs, stops the daemons
#
# Needs root and Debian's slurmctld, slurmd, slurm-client and munge
# (scripts/install-deps.sh build); the packages' own daemons and key are not
# used. The configuration and its traps: docs/slurm.md.

slurm_cluster_dir=
slurm_cluster_pids=()
slurm_cluster_why=

# A TCP port from which three in a row are free (slurmctld, slurmd n1, n2).
_slurm_free_ports() {
  python3 - <<'EOF'
import socket
for base in range(17000, 29000, 7):
    try:
        held = []
        for p in range(base, base + 3):
            s = socket.socket()
            s.bind(("127.0.0.1", p))
            held.append(s)
        print(base)
        break
    except OSError:
        pass
EOF
}

slurm_cluster_start() {
  local dir=$1 tool
  if [ "$(id -u)" -ne 0 ]; then
    slurm_cluster_why="needs root (slurmd runs jobs as their users); run the test suite as root"
    return 77
  fi
  for tool in munged slurmctld slurmd sbatch srun squeue scontrol scancel sinfo python3 runuser; do
    if ! command -v "$tool" >/dev/null; then
      slurm_cluster_why="$tool is not installed: run scripts/install-deps.sh build (as root) for Slurm and munge"
      return 77
    fi
  done
  if ! id munge >/dev/null 2>&1; then
    slurm_cluster_why="no munge user: reinstall the munge package (scripts/install-deps.sh build)"
    return 77
  fi
  mkdir -p "$dir"
  slurm_cluster_dir=$(cd "$dir" && pwd)
  local d=$slurm_cluster_dir host port
  host=$(hostname -s)
  port=$(_slurm_free_ports)
  if [ -z "$port" ]; then
    slurm_cluster_why="no three free TCP ports in a row between 17000 and 29000"
    return 1
  fi
  mkdir -p "$d/munge" "$d/state" "$d/spool/n1" "$d/spool/n2" "$d/run" "$d/log"
  # munge: its own key, socket and files, as the munge user.
  head -c 1024 /dev/urandom >"$d/munge/munge.key"
  chown -R munge: "$d/munge"
  chmod 0711 "$d/munge"
  chmod 0400 "$d/munge/munge.key"
  # The folder must be reachable by the munge user (mktemp -d makes 0700 ones).
  chmod o+x "$d"
  if ! runuser -u munge -- test -x "$d/munge"; then
    slurm_cluster_why="the munge user cannot reach $d/munge: give every folder above it o+x"
    return 1
  fi
  setsid runuser -u munge -- munged --foreground --force --socket="$d/munge/munge.socket" \
    --key-file="$d/munge/munge.key" --pid-file="$d/munge/munged.pid" \
    --log-file="$d/munge/munged.log" --seed-file="$d/munge/munged.seed" \
    >"$d/log/munged.out" 2>&1 &
  slurm_cluster_pids+=($!)

  for _ in $(seq 100); do
    [ -S "$d/munge/munge.socket" ] && break
    sleep 0.05
  done
  if [ ! -S "$d/munge/munge.socket" ]; then
    slurm_cluster_why="munged did not start: $(tail -n 3 "$d/munge/munged.log" "$d/log/munged.out" 2>/dev/null)"
    return 1
  fi

  local node="CPUs=2 Boards=1 SocketsPerBoard=1 CoresPerSocket=2 ThreadsPerCore=1 RealMemory=1000"
  cat >"$d/slurm.conf" <<EOF
ClusterName=strider-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$d/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool/%n
SlurmctldPidFile=$d/run/slurmctld.pid
SlurmdPidFile=$d/run/slurmd-%n.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd-%n.log
ProctrackType=proctrack/pgid
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SchedulerParameters=bf_interval=1,bf_hetjob_immediate
KillWait=10
NodeName=n1 NodeHostname=$host NodeAddr=127.0.0.1 Port=$((port + 1)) $node
NodeName=n2 NodeHostname=$host NodeAddr=127.0.0.1 Port=$((port + 2)) $node
PartitionName=debug Nodes=n[1-2] Default=YES DefaultTime=00:10:00 MaxTime=01:00:00 State=UP
EOF
  export SLURM_CONF=$d/slurm.conf
  setsid slurmctld -D -f "$SLURM_CONF" >"$d/log/slurmctld.out" 2>&1 &
  slurm_cluster_pids+=($!)
  setsid slurmd -D -f "$SLURM_CONF" -N n1 >"$d/log/slurmd-n1.out" 2>&1 &
  slurm_cluster_pids+=($!)
  setsid slurmd -D -f "$SLURM_CONF" -N n2 >"$d/log/slurmd-n2.out" 2>&1 &
  slurm_cluster_pids+=($!)
  local states
  for _ in $(seq 300); do
    states=$(sinfo -h -N -o %T 2>/dev/null | sort -u | tr '\n' ' ')
    [ "$states" = "idle " ] && [ "$(sinfo -h -N -o %N | sort -u | wc -l)" -eq 2 ] && return 0
    sleep 0.1
  done
  slurm_cluster_why="the nodes are not idle within 30 s (sinfo: ${states:-nothing}); logs in $d/log"
  return 1
}

slurm_cluster_stop() {
  [ -n "$slurm_cluster_dir" ] || return 0
  local jobs p
  jobs=$(squeue -h -o %i 2>/dev/null)
  # shellcheck disable=SC2086 # job ids are words
  if [ -n "$jobs" ]; then
    scancel $jobs 2>/dev/null
    for _ in $(seq 150); do # their steps end before the daemons do
      [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.1
    done
  fi
  for p in "${slurm_cluster_pids[@]}"; do kill -TERM -- "-$p" 2>/dev/null || kill -TERM "$p" 2>/dev/null; done
  for p in "${slurm_cluster_pids[@]}"; do
    for _ in $(seq 50); do
      kill -0 "$p" 2>/dev/null || break
      sleep 0.1
    done
    kill -KILL -- "-$p" 2>/dev/null || kill -KILL "$p" 2>/dev/null
    wait "$p" 2>/dev/null
  done
  slurm_cluster_pids=()
  return 0
}
