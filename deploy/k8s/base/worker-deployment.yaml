# The workers: docker-compose.yml's `worker` service. Scale at any time, also
# mid-run (`kubectl scale deployment worker --replicas=8`): workers may start
# before the coordinator, die or join whenever, and the result is the same
# bits. After the run's end (BYE) a worker exits 0 and is restarted, then
# waits for a coordinator: scale to 0 or delete the Deployment.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: worker
  labels:
    app.kubernetes.io/name: strider
    app.kubernetes.io/component: worker
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: strider
      app.kubernetes.io/component: worker
  template:
    metadata:
      labels:
        app.kubernetes.io/name: strider
        app.kubernetes.io/component: worker
    spec:
      automountServiceAccountToken: false # strider never talks to the API server
      # SIGTERM: a worker says BYE and exits; its units go to the others.
      terminationGracePeriodSeconds: 10
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: worker
          image: localhost/strider:latest
          imagePullPolicy: IfNotPresent
          command: [/bin/sh, /etc/strider/entry.sh]
          # docker-compose.yml's `command`, word for word.
          args:
            - worker
            - --connect
            - tcp://coordinator:5555
            - --threads
            - $(STRIDER_THREADS)
            - $(STRIDER_WORKER_ARGS)
          env:
            # One evaluation thread per CPU requested (rounded up): change the
            # request, not the variable (docker-compose.yml's default is 1).
            - name: STRIDER_THREADS
              valueFrom:
                resourceFieldRef:
                  containerName: worker
                  resource: requests.cpu
                  divisor: "1"
            - name: STRIDER_WORKER_ARGS
              valueFrom:
                configMapKeyRef: {name: strider-env, key: STRIDER_WORKER_ARGS}
            - name: STRIDER_HEALTH_FILE # the livenessProbe's file (strider-entry.sh)
              value: /tmp/strider.health
          # Alive = its connection loop turns (--health-file from the entry
          # point, refreshed every second): a worker stuck for a minute is
          # restarted. One that ends is restarted anyway; one that cannot
          # reach the coordinator keeps retrying, and stays alive.
          livenessProbe:
            exec:
              command: [strider, health, /tmp/strider.health, --max-age, "60", --quiet]
            initialDelaySeconds: 30
            periodSeconds: 20
            timeoutSeconds: 10
            failureThreshold: 3
          resources:
            # An ES worker thread is one environment and one policy: a few
            # MB. A3C learners (--algo a3c) hold more; raise the limit for them.
            requests:
              cpu: "1"
              memory: 128Mi
            limits:
              memory: 512Mi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: [ALL]
          volumeMounts:
            - name: entry
              mountPath: /etc/strider
              readOnly: true
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: entry
          configMap:
            name: strider-entry
            defaultMode: 0555
        - name: tmp
          emptyDir:
            sizeLimit: 64Mi
