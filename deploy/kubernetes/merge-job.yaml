# Merges the shards written by campaign-job.yaml and runs the gates. Create
# it after `kubectl wait --for=condition=complete job/ridgeline-campaign`;
# `ridgeline merge` refuses unless every flight index is present once.
apiVersion: batch/v1
kind: Job
metadata:
  name: ridgeline-merge
  labels:
    app.kubernetes.io/name: ridgeline
    app.kubernetes.io/component: campaign-merge
spec:
  backoffLimit: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: ridgeline
        app.kubernetes.io/component: campaign-merge
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: ridgeline:0.1.0
          command: ["/bin/sh", "-c"]
          args:
            - >-
              ridgeline merge /data/shards/* --out /data/merged --force &&
              mkdir -p /data/gates &&
              ridgeline gate /data/merged --force --junit /data/gates/junit.xml
              --markdown /data/gates/summary.md
          resources:
            requests:
              cpu: "1"
              memory: 512Mi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: ridgeline-campaign
