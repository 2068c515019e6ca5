# The coordinator: docker-compose.yml's `coordinator` service as a Job, since a
# run ends (exit code 0: the Job is complete). A pod that stops before the end
# (SIGTERM: strider checkpoints; the entry point then exits 143) or fails is
# replaced by one that resumes from the run folder on the `runs` claim
# (strider-entry.sh adds --resume), with the same bits as an uninterrupted run.
apiVersion: batch/v1
kind: Job
metadata:
  name: coordinator
  labels:
    app.kubernetes.io/name: strider
    app.kubernetes.io/component: coordinator
spec:
  # Pods that may fail before the Job does (evictions, preemptions and node
  # drains do not count: podFailurePolicy).
  backoffLimit: 6
  podFailurePolicy:
    rules:
      # strider's own failures, which a retry would only repeat: 1 could not
      # start (bind; a damaged checkpoint, add --fall-back to STRIDER_ARGS;
      # a damaged key file), 2 bad configuration, flags or a missing key
      # file, 3 a write failed (free space on the
      # claim), 100-114 and 127 flags its parser refused (CLI11). The pod's
      # log says which. Anything else (143 stopped, 137 killed) tries again.
      - action: FailJob
        onExitCodes:
          containerName: coordinator
          operator: In
          values: [1, 2, 3, 100, 101, 102, 103, 104, 105, 106, 107, 108, 109, 110, 111, 112, 113, 114, 127]
      - action: Ignore
        onPodConditions:
          - type: DisruptionTarget
            status: "True"
  template:
    metadata:
      labels:
        app.kubernetes.io/name: strider
        app.kubernetes.io/component: coordinator
    spec:
      restartPolicy: Never # a new pod for each attempt (podFailurePolicy needs it)
      automountServiceAccountToken: false # strider never talks to the API server
      # SIGTERM: strider writes the checkpoint at once (the running generation
      # is redone after the resume); docker-compose.yml's stop_grace_period is 30s.
      terminationGracePeriodSeconds: 60
      securityContext:
        # docker-compose.yml's STRIDER_USER default: the image's `strider`.
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001 # the claim is writable by the group
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: coordinator
          image: localhost/strider:latest
          imagePullPolicy: IfNotPresent
          command: [/bin/sh, /etc/strider/entry.sh]
          # docker-compose.yml's `command`, word for word ($(VAR) for ${VAR:-default}).
          args:
            - coordinator
            - --bind
            - tcp://0.0.0.0:5555
            - --out
            - /runs/$(STRIDER_RUN)
            - $(STRIDER_SECURITY)
            - $(STRIDER_ARGS)
          env:
            - name: STRIDER_HEALTH_FILE # the livenessProbe's file (strider-entry.sh)
              value: /tmp/strider.health
            - name: STRIDER_RUN
              valueFrom:
                configMapKeyRef: {name: strider-env, key: STRIDER_RUN}
            - name: STRIDER_SECURITY
              valueFrom:
                configMapKeyRef: {name: strider-env, key: STRIDER_SECURITY}
            - name: STRIDER_ARGS
              valueFrom:
                configMapKeyRef: {name: strider-env, key: STRIDER_ARGS}
          ports:
            - name: zmq
              containerPort: 5555
              protocol: TCP
          # Ready = bound and serving: strider writes the run folder's
          # `endpoint` after its bind (the entry point removes a stale one).
          readinessProbe:
            exec:
              command: [/bin/sh, -c, 'test -s "/runs/$STRIDER_RUN/endpoint"']
            periodSeconds: 5
          # Alive = its main loop turns: the entry point passes --health-file
          # $STRIDER_HEALTH_FILE, which the loop refreshes every second; a
          # loop stuck for a minute fails the probe and the container is
          # restarted (it resumes from its checkpoint). The first minute is
          # the start (reading a checkpoint, binding).
          livenessProbe:
            exec:
              command: [strider, health, /tmp/strider.health, --max-age, "60", --quiet]
            initialDelaySeconds: 60
            periodSeconds: 20
            timeoutSeconds: 10
            failureThreshold: 3
          resources:
            # Busy about 340 ms per generation beside 200 workers at
            # population 10,000, peak RSS 30 MB (docs/cluster.md#under-load).
            requests:
              cpu: 500m
              memory: 256Mi
            limits:
              memory: 1Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: [ALL]
          volumeMounts:
            - name: runs
              mountPath: /runs
            - name: entry
              mountPath: /etc/strider
              readOnly: true
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: runs
          persistentVolumeClaim:
            claimName: runs
        - name: entry
          configMap:
            name: strider-entry
            defaultMode: 0555
        - name: tmp
          emptyDir:
            sizeLimit: 64Mi
