# The run's configuration file (the strider-config ConfigMap) at /config.
apiVersion: batch/v1
kind: Job
metadata:
  name: coordinator
spec:
  template:
    spec:
      containers:
        - name: coordinator
          volumeMounts:
            - {name: config, mountPath: /config, readOnly: true}
      volumes:
        - name: config
          configMap: {name: strider-config}
