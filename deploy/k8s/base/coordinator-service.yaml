# The coordinator's name for the workers: tcp://coordinator:5555, as in
# docker-compose.yml (resolved in the workers' own namespace). A ClusterIP
# keeps one address across coordinator pods; workers reconnect to it after a
# restart (and look the name up again after 3 silent heartbeats).
apiVersion: v1
kind: Service
metadata:
  name: coordinator
  labels:
    app.kubernetes.io/name: strider
    app.kubernetes.io/component: coordinator
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: strider
    app.kubernetes.io/component: coordinator
  ports:
    - name: zmq
      port: 5555
      targetPort: zmq
      protocol: TCP
