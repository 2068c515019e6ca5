#!/usr/bin/env bash
# A real container cluster through docker-compose.yml, on rootful podman:
#   1. the base image with debootstrap (scripts/container-base.sh; reused
#      between runs), the strider image through the compose file (target
#      `prebuilt`: the binary under test, so no compile in the image),
#   2. three worker containers started before the coordinator (its name does
#      not resolve yet: they must keep retrying), then the coordinator,
#   3. mid-run: scaled to five workers, one worker SIGKILLed (podman kill),
#   4. the final checkpoint must be bit-identical (strider inspect: params,
#      optimizer, normaliser, counters) to `strider train` run locally with
#      the same configuration and seed.
# Everything it makes (containers, network, volume, image tag, the podman API
# service, temporary files) is removed on exit, also on failure. Exits 77
# (CTest: skipped) with the reason where containers cannot run.
#
#   bash tests/container/compose_cluster_test.sh build/app/strider
#
# Needs root and scripts/install-deps.sh's container packages. Set
# STRIDER_CONTAINER_TEST_KEEP=1 to keep the temporary folder for a look. Every
# step is time-bounded (in all at most about 27 minutes, the first run on a
# machine included; CTest's limit is 30) so that the clean-up always runs.
set -euo pipefail

# shellcheck source=tests/test_exits.sh
source "$(dirname "${BASH_SOURCE[0]}")/../test_exits.sh"
say() { echo "[container-test $(date +%T)] $*"; }

[ $# -eq 1 ] || fail "usage: $0 PATH/TO/strider (the binary under test)"
binary=$(readlink -f "$1")
[ -x "$binary" ] || fail "no strider binary at $1: build it first (scripts/build.sh)"
repo=$(cd "$(dirname "$0")/../.." && pwd)

# The run: a walking policy's episodes are long enough (about 1-3 s per
# generation here) to scale and kill mid-run.
generations=30
run_flags=(--seed 11 --population 48 --generations "$generations" --eval-every 5)
base_image=localhost/strider-base:bookworm

# --- Can this machine run containers at all? --------------------------------
[ "$(id -u)" -eq 0 ] || skip "needs root (rootful podman); run the test suite as root"
for tool in podman runc docker-compose debootstrap iptables python3; do
  command -v "$tool" >/dev/null ||
    skip "$tool is not installed: run scripts/install-deps.sh (as root) to install the container tools"
done
[ -x /usr/lib/podman/netavark ] && [ -x /usr/lib/podman/aardvark-dns ] ||
  skip "netavark / aardvark-dns are not installed: run scripts/install-deps.sh"
unshare --pid --mount --net --uts --ipc --fork true 2>/dev/null ||
  skip "this machine cannot create namespaces (inside an unprivileged container?)"

exec 3>&1 4>&2 # the test's own output, for cleanup()
tmp=$(mktemp -d /var/tmp/strider-container-test.XXXXXX)
project=strider-ctest-$$
image=localhost/strider-ctest:$$
service_pid=
compose_up=0

# Removes, without the API, what a compose project of this test left in podman.
remove_project() {
  local project=$1 ids
  ids=$(podman ps -aq --filter "label=com.docker.compose.project=$project" 2>/dev/null)
  [ -n "$ids" ] && podman rm -f $ids >/dev/null 2>&1
  podman network exists "${project}_default" 2>/dev/null && podman network rm -f "${project}_default" >/dev/null 2>&1
  podman volume exists "${project}_runs" 2>/dev/null && podman volume rm -f "${project}_runs" >/dev/null 2>&1
  podman image exists "localhost/strider-ctest:${project#strider-ctest-}" 2>/dev/null &&
    podman rmi -f "localhost/strider-ctest:${project#strider-ctest-}" >/dev/null 2>&1
  return 0
}

cleanup() {
  local rc=$?
  set +e
  trap - EXIT INT TERM
  exec 1>&3 2>&4 # a signal may arrive while a command's output goes to a log
  say "cleaning up (exit status $rc)"
  if [ "$compose_up" = 1 ]; then
    compose down --volumes --remove-orphans --timeout 3 >"$tmp/down.log" 2>&1 ||
      cat "$tmp/down.log"
  fi
  remove_project "$project" # whatever the API did not remove
  if [ -n "$service_pid" ]; then
    kill "$service_pid" 2>/dev/null
    wait "$service_pid" 2>/dev/null
  fi
  if [ "${STRIDER_CONTAINER_TEST_KEEP:-0}" = 1 ]; then
    say "kept $tmp"
  else
    rm -rf "$tmp"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# --- podman: its configuration for this machine, then its API for compose ---
bash "$repo/scripts/podman-conf.sh" "$tmp/containers.conf"
export CONTAINERS_CONF=$tmp/containers.conf
podman info >"$tmp/info.log" 2>&1 || skip "podman cannot run here: $(tail -n 3 "$tmp/info.log")"

# What an earlier run that was killed (and so could not clean up) left.
for stale in $(podman ps -a --format '{{index .Labels "com.docker.compose.project"}}' |
  grep '^strider-ctest-[0-9]*$' | sort -u); do
  if ! kill -0 "${stale#strider-ctest-}" 2>/dev/null; then
    say "removing the containers of an earlier, killed run ($stale)"
    remove_project "$stale"
  fi
done

t0=$SECONDS
timeout 600 bash "$repo/scripts/container-base.sh" "$base_image" ||
  fail "could not make the base image $base_image (scripts/container-base.sh, within 600 s)"
base_seconds=$((SECONDS - t0))

if ! podman run --rm --network none "$base_image" true >"$tmp/smoke.log" 2>&1; then
  skip "this machine cannot start containers (podman run of $base_image: $(tail -n 3 "$tmp/smoke.log"))"
fi

say "starting the podman API service"
podman system service --time=0 "unix://$tmp/podman.sock" >"$tmp/service.log" 2>&1 &
service_pid=$!
for _ in $(seq 50); do
  [ -S "$tmp/podman.sock" ] && break
  sleep 0.2
done
[ -S "$tmp/podman.sock" ] || fail "the podman API service did not start: $(cat "$tmp/service.log")"
export DOCKER_HOST=unix://$tmp/podman.sock

# --- The image, through the compose file -------------------------------------
# A build context holding only what the `prebuilt` target reads.
mkdir -p "$tmp/context/docker" "$tmp/runs"
cp "$repo/Dockerfile" "$tmp/context/"
cp "$repo/docker/runtime-packages" "$tmp/context/docker/"
cp "$binary" "$tmp/context/strider"
export STRIDER_IMAGE=$image STRIDER_CONTEXT=$tmp/context STRIDER_TARGET=prebuilt \
  STRIDER_BINARY=strider STRIDER_BASE_IMAGE=$base_image STRIDER_RUNS=$tmp/runs \
  STRIDER_ARGS="${run_flags[*]} --init-from /runs/init.pb"
# Each call bounded: up, ps and down take seconds.
compose() { timeout 120 docker-compose -f "$repo/docker-compose.yml" -p "$project" "$@"; }

say "building $image through docker-compose.yml (target prebuilt)"
t0=$SECONDS
timeout 300 docker-compose -f "$repo/docker-compose.yml" -p "$project" build coordinator \
  >"$tmp/build.log" 2>&1 || {
  tail -n 30 "$tmp/build.log"
  fail "the image build failed or took over 300 s (log above)"
}
build_seconds=$((SECONDS - t0))

# The run folder is a host folder owned by the image's user.
cp "$repo/policies/es_bipedal_walker.pb" "$tmp/runs/init.pb"
chown -R 10001:10001 "$tmp/runs"
metrics=$tmp/runs/es/metrics.jsonl
rows() { if [ -f "$metrics" ]; then wc -l <"$metrics"; else echo 0; fi; }
container_state() { podman inspect --format '{{.State.Status}}' "$1" 2>/dev/null || echo gone; }

# --- The cluster --------------------------------------------------------------
compose_up=1
t_run=$SECONDS
run_deadline=$((SECONDS + 360)) # the whole container run, from here
say "starting 3 workers before the coordinator"
compose up -d --no-deps --scale worker=3 worker >"$tmp/up.log" 2>&1 || {
  cat "$tmp/up.log"
  fail "docker-compose up of the workers failed"
}
sleep 4 # they try to resolve `coordinator`, which does not exist yet
say "starting the coordinator"
compose up -d --no-deps coordinator >>"$tmp/up.log" 2>&1 || {
  cat "$tmp/up.log"
  fail "docker-compose up of the coordinator failed"
}
coordinator=$(compose ps -q coordinator)
[ -n "$coordinator" ] || fail "docker-compose ps shows no coordinator container"

# What a stuck cluster looks like, for the failure message: every container's
# state and last log lines, and whether the workers can resolve the
# coordinator's name (the compose network's DNS, aardvark-dns).
dump_cluster() {
  local id
  echo "--- containers:"
  podman ps -a --filter "label=com.docker.compose.project=$project" \
    --format '{{.ID}} {{.Names}} {{.Status}}' 2>&1
  for id in $(podman ps -aq --filter "label=com.docker.compose.project=$project" 2>/dev/null); do
    echo "--- $(podman inspect --format '{{.Name}}' "$id" 2>/dev/null), its last log lines:"
    podman logs "$id" 2>&1 | tail -n 15
  done
  for id in $(compose ps -q worker 2>/dev/null); do
    if [ "$(container_state "$id")" = running ]; then
      echo "--- name lookup of 'coordinator' from worker ${id:0:12}:"
      timeout 10 podman exec "$id" getent hosts coordinator 2>&1 || echo "(does not resolve)"
      break
    fi
  done
  echo "--- aardvark-dns processes:"
  pgrep -a aardvark-dns 2>&1 || echo "(none)"
}

# Waits until the coordinator has written $1 metrics rows (generations).
wait_rows() {
  local want=$1
  while [ "$(rows)" -lt "$want" ]; do
    if [ "$(container_state "$coordinator")" != running ]; then
      dump_cluster
      fail "the coordinator stopped after $(rows) generation(s), before $want (its log above)"
    fi
    if [ $SECONDS -ge $run_deadline ]; then
      dump_cluster
      fail "no $want generations after 360 s ($(rows) done; the cluster's state above)"
    fi
    sleep 0.5
  done
}

wait_rows 2
say "generation $(rows) done: scaling to 5 workers"
compose up -d --no-deps --no-recreate --scale worker=5 worker >>"$tmp/up.log" 2>&1 || {
  cat "$tmp/up.log"
  fail "docker-compose up --scale worker=5 failed"
}
wait_rows 4
mapfile -t workers < <(compose ps -q worker)
[ "${#workers[@]}" -eq 5 ] || fail "expected 5 worker containers, docker-compose ps shows ${#workers[@]}"
victim=${workers[0]}
say "generation $(rows) done: killing worker ${victim:0:12}"
podman kill "$victim" >/dev/null
at_kill=$(rows)
[ "$at_kill" -lt "$generations" ] ||
  fail "the run had finished before the kill: make it longer (more generations)"

say "waiting for the coordinator to finish"
coordinator_rc=$(timeout $((run_deadline - SECONDS)) podman wait "$coordinator") || {
  dump_cluster
  fail "the coordinator did not finish within 360 s ($(rows) generations done; the cluster's state above)"
}
podman logs "$coordinator" >"$tmp/coordinator.log" 2>&1
[ "$coordinator_rc" = 0 ] || {
  tail -n 20 "$tmp/coordinator.log"
  fail "the coordinator exited with status $coordinator_rc (log above)"
}
run_seconds=$((SECONDS - t_run))
# The surviving workers leave when the coordinator says BYE.
for w in "${workers[@]:1}"; do
  rc=$(timeout 20 podman wait "$w") || fail "worker ${w:0:12} still runs 20 s after the run ended"
  [ "$rc" = 0 ] || fail "worker ${w:0:12} exited with status $rc: $(podman logs "$w" 2>&1 | tail -n 5)"
done
max_workers=$(python3 -c 'import json, sys
print(max(json.loads(l)["workers"] for l in open(sys.argv[1])))' "$metrics")
[ "$max_workers" -ge 5 ] || fail "the coordinator never saw 5 workers (at most $max_workers)"
reassigned=$(python3 -c 'import json, sys
print(sum(json.loads(l)["units_reassigned"] for l in open(sys.argv[1])))' "$metrics")
say "containers: $(rows) generations in ${run_seconds} s, up to $max_workers workers, killed one" \
  "after generation $at_kill, $reassigned unit(s) reassigned"

# --- The same run locally ----------------------------------------------------
say "the same run locally (strider train, 2 workers)"
t0=$SECONDS
timeout 300 "$binary" train --workers 2 "${run_flags[@]}" --init-from "$repo/policies/es_bipedal_walker.pb" \
  --out "$tmp/local" --quiet >"$tmp/local.log" 2>&1 || {
  tail -n 20 "$tmp/local.log"
  fail "the local run failed or took over 300 s (log above)"
}
local_seconds=$((SECONDS - t0))

# From `generation` on, everything but the wall clock and run id must match.
"$binary" inspect "$tmp/runs/es" | grep -v -e '^run_id ' -e '^elapsed_seconds ' >"$tmp/containers.txt"
"$binary" inspect "$tmp/local" | grep -v -e '^run_id ' -e '^elapsed_seconds ' >"$tmp/local.txt"
grep -q "^generation $generations\$" "$tmp/local.txt" ||
  fail "the local run stopped early: $(head -n1 "$tmp/local.txt")"
if ! diff -u "$tmp/local.txt" "$tmp/containers.txt"; then
  fail "the container run's final checkpoint differs from the local run's (diff above: - local, + containers)"
fi
say "bit-identical: $(grep '^params ' "$tmp/containers.txt")"
say "times: base image ${base_seconds} s, image build ${build_seconds} s, container run" \
  "${run_seconds} s, local run ${local_seconds} s"
echo PASSED
