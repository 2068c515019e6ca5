# strider's ES cluster on Kubernetes: one coordinator (a Job, its run folder
# on a PersistentVolumeClaim, a Service), any number of workers (a Deployment:
# `kubectl scale deployment worker --replicas=8`). The counterpart of
# docker-compose.yml, with the same image, commands and variables
# (docs/kubernetes.md; tests/k8s/ checks that they agree).
#
#   kubectl create namespace strider-run
#   kubectl apply -k deploy/k8s/base -n strider-run
#
# No namespace is named here: the objects go where -n (or an overlay's
# `namespace:`) puts them, one run per namespace. This base binds the
# coordinator with --insecure (plain TCP), as docker-compose.yml does; the
# NetworkPolicy lets only the run's workers reach it (where the cluster's
# network plugin enforces NetworkPolicies). CURVE: overlays/curve.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization

resources:
  - runs-pvc.yaml
  - coordinator-job.yaml
  - coordinator-service.yaml
  - worker-deployment.yaml
  - network-policy.yaml

configMapGenerator:
  # docker-compose.yml's variables and their defaults (an overlay changes them
  # with `behavior: merge`). STRIDER_THREADS is not here: each worker runs as
  # many threads as it requests CPUs (worker-deployment.yaml).
  - name: strider-env
    literals:
      - STRIDER_RUN=es
      - STRIDER_SECURITY=--insecure
      - STRIDER_ARGS=
      - STRIDER_WORKER_ARGS=
  # The containers' entry point (words, resume, exit codes: its header).
  - name: strider-entry
    files:
      - entry.sh=strider-entry.sh
