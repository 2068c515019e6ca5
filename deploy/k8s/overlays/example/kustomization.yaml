# An example of a run's own overlay: copy this folder, then change what it
# sets. CURVE (overlays/curve) in a namespace of the run's own, an image
# from a registry, a configuration file and flags, and 8 workers of 4
# threads each.
#
#   kubectl create namespace strider-walker
#   (the three CURVE Secrets in it: overlays/curve/kustomization.yaml)
#   kubectl apply -k deploy/k8s/overlays/example
#   kubectl -n strider-walker logs -f job/coordinator
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization

resources:
  - ../curve

namespace: strider-walker

images:
  - name: localhost/strider
    newName: registry.example.com/strider
    newTag: "1.0"

configMapGenerator:
  - name: strider-env
    behavior: merge
    literals:
      - STRIDER_RUN=walker
      - STRIDER_ARGS=--config /config/walker.toml --seed 3
  # The configuration file, mounted by coordinator-config.yaml.
  - name: strider-config
    files:
      - walker.toml

replicas:
  - name: worker
    count: 8

patches:
  - path: coordinator-config.yaml
  # 4 evaluation threads per worker: STRIDER_THREADS follows the CPU request.
  - target:
      kind: Deployment
      name: worker
    patch: |-
      - op: replace
        path: /spec/template/spec/containers/0/resources/requests/cpu
        value: "4"
