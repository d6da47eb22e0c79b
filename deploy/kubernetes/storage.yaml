# Shared volume for shard outputs (ReadWriteMany: every shard pod and the
# merge pod mount it).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: ridgeline-campaign
  labels:
    app.kubernetes.io/name: ridgeline
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 10Gi
