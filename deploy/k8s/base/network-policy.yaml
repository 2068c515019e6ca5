# Only this run's workers (pods of the namespace labelled as workers) reach
# the coordinator's port. docker-compose.yml's --insecure rests on its private
# network; a cluster's pod network is shared, and this policy takes that
# network's place where the network plugin enforces NetworkPolicies (most do;
# some, such as plain flannel, ignore them: then use overlays/curve). Workers
# elsewhere (overlays/curve with the port exposed) need a rule of their own.
apiVersion: networking.k8s.io/v1
kind: NetworkPolicy
metadata:
  name: coordinator
  labels:
    app.kubernetes.io/name: strider
spec:
  podSelector:
    matchLabels:
      app.kubernetes.io/name: strider
      app.kubernetes.io/component: coordinator
  policyTypes: [Ingress]
  ingress:
    - from:
        - podSelector:
            matchLabels:
              app.kubernetes.io/name: strider
              app.kubernetes.io/component: worker
      ports:
        - port: 5555
          protocol: TCP
