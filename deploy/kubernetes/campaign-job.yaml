# A Ridgeline campaign as a Kubernetes Indexed Job: completion index I of
# `completions` N flies shard I/N of the spec mounted from the
# ridgeline-campaign-spec ConfigMap and writes /data/shards/I on the shared
# ridgeline-campaign volume. backoffLimitPerIndex retries one failed shard
# without failing the others; a re-run of an index resumes its shard.
# Keep `completions` and the N in --shard equal.
apiVersion: batch/v1
kind: Job
metadata:
  name: ridgeline-campaign
  labels:
    app.kubernetes.io/name: ridgeline
    app.kubernetes.io/component: campaign-shard
spec:
  completionMode: Indexed
  completions: 3
  parallelism: 3
  backoffLimitPerIndex: 2
  maxFailedIndexes: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: ridgeline
        app.kubernetes.io/component: campaign-shard
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: ridgeline:0.1.0
          command: ["/bin/sh", "-c"]
          args:
            - >-
              out=/data/shards/$JOB_COMPLETION_INDEX;
              resume=; [ -f "$out/manifest.json" ] && resume=--resume;
              exec ridgeline run /spec/campaign.json --out "$out"
              --shard "$JOB_COMPLETION_INDEX/3" --threads 1 $resume
          resources:
            requests:
              cpu: "1"
              memory: 512Mi
            limits:
              memory: 1Gi
          volumeMounts:
            - name: spec
              mountPath: /spec
              readOnly: true
            - name: data
              mountPath: /data
      volumes:
        - name: spec
          configMap:
            name: ridgeline-campaign-spec
        - name: data
          persistentVolumeClaim:
            claimName: ridgeline-campaign
