# shellcheck shell=bash
# Sourced by the shell tests that CTest runs with SKIP_RETURN_CODE 77
# (tests/container/compose_cluster_test.sh, tests/k8s/manifests_test.sh).
# skip WHY...: says why and exits 77 (CTest: skipped).
# fail WHY...: says why on stderr and exits 1.
SKIP=77
skip() {
  echo "SKIPPED: $*"
  exit "$SKIP"
}
fail() {
  echo "FAILED: $*" >&2
  exit 1
}
