#!/bin/sh
# The containers' entry point in deploy/k8s/ (mounted from the strider-entry
# ConfigMap): runs `strider ARGS...` as docker-compose.yml's commands do, plus
# what a cluster that restarts pods by itself needs.
#
# 1. Words. Kubernetes puts each $(VAR) of a container's args into one
#    argument ("$(STRIDER_ARGS)" arrives as "--seed 3 --generations 300");
#    compose splits its command line into words. The arguments are split here
#    at blanks (no quotes, no globbing; empty ones vanish), as compose does
#    with these unquoted variables.
# 2. The coordinator (first word `coordinator`) resumes by itself. A pod that
#    starts again (its node drained, the pod evicted, a crash) runs the same
#    command, which without --resume would start the run over in the same
#    folder: when the run folder (--out) holds checkpoints/latest.pb,
#    --resume is added. Its stale `endpoint` file is removed first, so that
#    the readiness probe (the file exists) means "bound and serving".
# 3. A stop is not an end. On SIGTERM (pod deletion, eviction, drain) strider
#    writes a checkpoint and exits 0; this script then exits 143, so that the
#    Job counts the pod as failed and starts one that resumes, instead of
#    taking the run as complete. strider's own codes pass through: 0 the run
#    finished, 1 it could not start, 2 bad flags or configuration, 3 a write
#    failed, 100-114 and 127 flags refused (the Job fails at once on these).
# 4. Liveness. With STRIDER_HEALTH_FILE set (the manifests set it), the
#    coordinator and workers get --health-file "$STRIDER_HEALTH_FILE": their
#    main loop refreshes it every second, and the livenessProbe
#    (`strider health FILE --max-age S`) fails once it goes stale. A file
#    left by the container's previous start (an emptyDir outlives a
#    restart) is removed first.
# Workers are exec'd: they need the words and the health file.
set -eu

set -f
# shellcheck disable=SC2048,SC2086 # splitting into words is the point
set -- $*
set +f
if [ $# -eq 0 ]; then
  echo "strider-entry: no arguments: give a strider subcommand and its flags" >&2
  exit 2
fi
if [ -n "${STRIDER_HEALTH_FILE:-}" ] && { [ "$1" = coordinator ] || [ "$1" = worker ]; }; then
  rm -f "$STRIDER_HEALTH_FILE"
  set -- "$@" --health-file "$STRIDER_HEALTH_FILE"
fi
[ "$1" = coordinator ] || exec strider "$@"

out=runs/es # `strider coordinator`'s default --out
resume=
prev=
for arg in "$@"; do
  [ "$prev" != --out ] || out=$arg
  case "$arg" in
  --out=*) out=${arg#--out=} ;;
  --resume) resume=given ;;
  esac
  prev=$arg
done
if [ -z "$resume" ] && [ -e "$out/checkpoints/latest.pb" ]; then
  echo "strider-entry: $out holds checkpoints/latest.pb: resuming the run (--resume)" >&2
  set -- "$@" --resume
fi
rm -f "$out/endpoint"

stopped=0
pid=
trap 'stopped=1; [ -z "$pid" ] || kill -TERM "$pid" 2>/dev/null || true' TERM INT
strider "$@" &
pid=$!
rc=0
wait "$pid" || rc=$?
if [ "$stopped" = 1 ]; then
  # The signal ended the first wait; this one waits for the checkpoint.
  again=0
  wait "$pid" || again=$?
  [ "$again" = 127 ] || rc=$again # 127: it had already been waited for
  if [ "$rc" = 0 ]; then
    echo "strider-entry: stopped by a signal after a checkpoint: exit 143, so that the" \
      "Job starts a pod that resumes the run" >&2
    exit 143
  fi
fi
exit "$rc"
