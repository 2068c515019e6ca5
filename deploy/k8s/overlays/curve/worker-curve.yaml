# The workers with CURVE: their key pair and the coordinator's public key
# (docker-compose.curve.yml's worker).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: worker
spec:
  template:
    spec:
      initContainers:
        - name: curve-keys
          image: localhost/strider:latest
          imagePullPolicy: IfNotPresent
          command:
            - /bin/sh
            - -c
            - >-
              set -eu; umask 077;
              cp /secrets/key/worker.key /secrets/key/coordinator.pub /keys/
          resources:
            requests: {cpu: 10m, memory: 16Mi}
            limits: {memory: 64Mi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: [ALL]
          volumeMounts:
            - {name: keys, mountPath: /keys}
            - {name: curve-key, mountPath: /secrets/key, readOnly: true}
      containers:
        - name: worker
          # docker-compose.curve.yml's `command`, word for word.
          args:
            - worker
            - --connect
            - tcp://coordinator:5555
            - --threads
            - $(STRIDER_THREADS)
            - --curve-secret
            - /keys/worker.key
            - --curve-server-key
            - /keys/coordinator.pub
            - $(STRIDER_WORKER_ARGS)
          volumeMounts:
            - {name: keys, mountPath: /keys, readOnly: true}
      volumes:
        - name: keys
          emptyDir: {medium: Memory, sizeLimit: 4Mi}
        - name: curve-key
          secret: {secretName: strider-worker-curve, defaultMode: 0440}
