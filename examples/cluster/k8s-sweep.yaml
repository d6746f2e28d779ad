# The sweep in sweep.env as a Kubernetes Indexed Job: the pod of completion index K runs
# shard K + 1 (Kubernetes counts from 0, scriber's --shard from 1), all writing to one
# shared volume; a second Job merges the shards when every pod has succeeded:
#
#   kubectl apply -f examples/cluster/k8s-sweep.yaml
#   kubectl wait --for=condition=complete --timeout=1h job/scriber-sweep
#   kubectl apply -f examples/cluster/k8s-merge.yaml
#   kubectl wait --for=condition=complete --timeout=10m job/scriber-sweep-merge
#   # then copy /work/scriber-cluster/merged off the volume (kubectl cp from a pod that mounts it)
#
# The image holds the scriber binary at /usr/local/bin/scriber and this repository's
# examples/ under /scriber (examples/cluster/Dockerfile builds one). completions, parallelism
# and SHARDS must be the same number.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: scriber-work
spec:
  # Every shard's pod writes here at once: a volume many nodes can mount (NFS, CephFS, EFS...).
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 1Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: scriber-sweep
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 4
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: scriber:latest
          workingDir: /scriber
          env:
            - name: SHARDS
              value: "4"
            - name: WORK
              value: /work/scriber-cluster
            - name: JOBS
              value: "2"
            - name: SCRIBER
              value: /usr/local/bin/scriber
          # local.sh runs this very line with JOB_COMPLETION_INDEX set.
          command: ["sh", "-c", "sh examples/cluster/shard.sh $((JOB_COMPLETION_INDEX + 1))"]
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
          volumeMounts:
            - name: work
              mountPath: /work
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: scriber-work
