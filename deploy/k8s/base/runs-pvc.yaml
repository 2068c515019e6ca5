# The run folders (docker-compose.yml's `runs` volume, STRIDER_RUNS): the
# coordinator's --out is /runs/$STRIDER_RUN on it. It outlives the Job, so a
# new coordinator resumes from it. The cluster's default StorageClass.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: runs
  labels:
    app.kubernetes.io/name: strider
spec:
  accessModes:
    - ReadWriteOnce
  resources:
    requests:
      # A run folder of this project's history is under 10 MB (checkpoints
      # of 2,804 parameters, metrics, TensorBoard events).
      storage: 1Gi
