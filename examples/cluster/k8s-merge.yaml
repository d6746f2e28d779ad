# Merges the shards of k8s-sweep.yaml into /work/scriber-cluster/merged once that Job is
# complete (see k8s-sweep.yaml for the commands).
apiVersion: batch/v1
kind: Job
metadata:
  name: scriber-sweep-merge
spec:
  backoffLimit: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: scriber:latest
          workingDir: /scriber
          env:
            - name: WORK
              value: /work/scriber-cluster
            - name: SCRIBER
              value: /usr/local/bin/scriber
          command: ["sh", "examples/cluster/merge.sh"]
          volumeMounts:
            - name: work
              mountPath: /work
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: scriber-work
