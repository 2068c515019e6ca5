# The coordinator with CURVE: its key pair and the allowed workers' public
# keys (docker-compose.curve.yml's coordinator).
apiVersion: batch/v1
kind: Job
metadata:
  name: coordinator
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
              set -eu; umask 077; mkdir -p /keys/workers;
              cp /secrets/key/coordinator.key /keys/;
              cp /secrets/allow/*.pub /keys/workers/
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
            - {name: curve-allow, mountPath: /secrets/allow, readOnly: true}
      containers:
        - name: coordinator
          # docker-compose.curve.yml's `command`, word for word.
          args:
            - coordinator
            - --bind
            - tcp://0.0.0.0:5555
            - --out
            - /runs/$(STRIDER_RUN)
            - --curve-secret
            - /keys/coordinator.key
            - --curve-allow
            - /keys/workers
            - $(STRIDER_ARGS)
          volumeMounts:
            - {name: keys, mountPath: /keys, readOnly: true}
      volumes:
        - name: keys
          emptyDir: {medium: Memory, sizeLimit: 4Mi}
        - name: curve-key
          secret: {secretName: strider-coordinator-curve, defaultMode: 0440}
        - name: curve-allow
          secret: {secretName: strider-curve-allow, defaultMode: 0440}
