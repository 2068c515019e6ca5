#!/usr/bin/env bash
# Writes a containers.conf for rootful podman on hosts like this project's
# machines (Debian 12, hybrid cgroup v1/v2, root without CAP_SYS_RESOURCE), to
# be used through CONTAINERS_CONF=FILE by every podman call, the API service
# included. Nothing goes into /etc.
#
#   bash scripts/podman-conf.sh /tmp/strider-containers.conf
#   export CONTAINERS_CONF=/tmp/strider-containers.conf
#
# - runc, cgroupfs, file events: crun refuses hybrid cgroups, and there is no
#   systemd to manage them.
# - default_ulimits: podman asks for 1048576 open files and processes, which
#   setrlimit refuses here; the limits this machine really allows are read now
#   (`ulimit -Hn`, `ulimit -Hu` capped at kernel.pid_max).
# - netavark: set explicitly, or podman warns about a stale CNI config.
set -euo pipefail

if [ $# -ne 1 ]; then
  echo "usage: $0 OUT_FILE   (writes a containers.conf to OUT_FILE)" >&2
  exit 2
fi
out=$1

limit() {  # the hard limit, or fallback when unlimited
  local v
  v=$(ulimit -H "$1")
  [ "$v" = unlimited ] && v=$2
  echo "$v"
}
nofile=$(limit -n 1048576)
nproc=$(limit -u 1048576)
pid_max=$(cat /proc/sys/kernel/pid_max)
[ "$nproc" -gt "$pid_max" ] && nproc=$pid_max

cat >"$out" <<EOF
# Written by strider's scripts/podman-conf.sh on $(date -u +%Y-%m-%dT%H:%M:%SZ) for this host.
[containers]
default_ulimits = ["nofile=${nofile}:${nofile}", "nproc=${nproc}:${nproc}"]

[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"
events_logger = "file"

[network]
network_backend = "netavark"
EOF
