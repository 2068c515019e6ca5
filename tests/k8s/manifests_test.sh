#!/usr/bin/env bash
# The Kubernetes manifests (deploy/k8s/) without a cluster: every
# kustomization rendered with `kubectl kustomize`, every object checked
# against the Kubernetes API schema (strictly: unknown fields too), the
# references between them, and their agreement with docker-compose.yml and
# docker-compose.curve.yml (tests/k8s/check_manifests.cjs says what exactly).
# Nothing is applied: no cluster runs here (`kubectl apply --dry-run=client`
# needs one too).
#
#   bash tests/k8s/manifests_test.sh REPO CACHE_DIR
#
# CACHE_DIR (the build tree's k8s-test/) receives the npm packages of
# tests/k8s/package-lock.json (kubernetes-models, yaml) on the first run, and
# the rendered manifests. Exits 77 (CTest: skipped) with the reason when
# kubectl, node or npm is missing or the packages cannot be installed.
set -euo pipefail

# shellcheck source=tests/test_exits.sh
source "$(dirname "${BASH_SOURCE[0]}")/../test_exits.sh"

[ $# -eq 2 ] || fail "usage: $0 REPO CACHE_DIR"
repo=$(cd "$1" && pwd)
mkdir -p "$2"
cache=$(cd "$2" && pwd)

for tool in kubectl node npm; do
  command -v "$tool" >/dev/null ||
    skip "$tool is not installed (kubectl renders the manifests, node and npm run the schema check)"
done
kubectl kustomize --help >/dev/null 2>&1 || skip "this kubectl has no kustomize (kubectl 1.14 or later has)"

# The packages, pinned by the lock file; installed again only when it changed.
lock=$repo/tests/k8s/package-lock.json
if ! cmp -s "$lock" "$cache/installed-package-lock.json" || [ ! -d "$cache/node_modules" ]; then
  rm -rf "$cache/node_modules" "$cache/installed-package-lock.json"
  cp "$repo/tests/k8s/package.json" "$lock" "$cache/"
  echo "installing kubernetes-models and yaml into $cache (npm ci)"
  if ! (cd "$cache" && timeout 300 npm ci --no-audit --no-fund --ignore-scripts --loglevel=error) \
    >"$cache/npm.log" 2>&1; then
    tail -n 20 "$cache/npm.log"
    skip "npm ci could not install tests/k8s/package-lock.json (no npm registry reachable?): see above"
  fi
  cp "$lock" "$cache/installed-package-lock.json"
fi

# Every kustomization under deploy/k8s/.
mapfile -t dirs < <(cd "$repo" && find deploy/k8s -name kustomization.yaml -printf '%h\n' | sort)
[ ${#dirs[@]} -gt 0 ] || fail "no kustomization.yaml under $repo/deploy/k8s"
renderings=()
for dir in "${dirs[@]}"; do
  out=$cache/rendered/${dir//\//-}.yaml
  mkdir -p "$cache/rendered"
  kubectl kustomize "$repo/$dir" >"$out" || fail "kubectl kustomize $dir failed (above)"
  renderings+=("$dir=$out")
done
node "$repo/tests/k8s/check_manifests.cjs" "$repo" "$cache" "${renderings[@]}"
