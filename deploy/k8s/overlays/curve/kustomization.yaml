# CURVE (the counterpart of docker-compose.curve.yml): traffic encrypted, and
# only workers whose public key is allowed get in. The keys are three Secrets
# of the namespace, made once with `strider keygen` and `kubectl create
# secret` (nothing of them is in these files):
#
#   mkdir -p keys/workers
#   strider keygen --out keys/coordinator && strider keygen --out keys/worker
#   cp keys/worker.pub keys/workers/          # and the keys of workers elsewhere
#   kubectl -n NS create secret generic strider-coordinator-curve --from-file=keys/coordinator.key
#   kubectl -n NS create secret generic strider-worker-curve \
#     --from-file=keys/worker.key --from-file=keys/coordinator.pub
#   kubectl -n NS create secret generic strider-curve-allow --from-file=keys/workers/
#   kubectl apply -k deploy/k8s/overlays/curve -n NS
#
# Each pod's init container copies its keys from the Secret into a memory
# folder at /keys (mode 0600, owned by the strider user), the layout of
# docker-compose.curve.yml's /keys: strider refuses a key pair that group or
# others may read, which a Secret volume with fsGroup always is. STRIDER_SECURITY
# is not used here.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization

resources:
  - ../../base

patches:
  - path: coordinator-curve.yaml
  - path: worker-curve.yaml
