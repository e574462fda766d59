# A touchdown campaign as a Kubernetes Indexed Job: pod i runs shard i of
# `completions`, writing its rows to a shared volume; merge them afterwards:
#
#   kubectl apply -f examples/k8s-campaign-job.yaml
#   kubectl wait --for=condition=complete job/touchdown-campaign --timeout=2h
#   touchdown merge /results/shard-*.csv --rows /results/rows.csv --json -o /results/summary.json
#
# The image must hold the touchdown binary and the campaign file (the shipped
# campaigns are built in: `--campaign dispersed-s2` needs no file).
apiVersion: batch/v1
kind: Job
metadata:
  name: touchdown-campaign
spec:
  completionMode: Indexed
  completions: 16          # shards: must equal N in --shard I/N below
  parallelism: 16
  backoffLimit: 4          # a failed shard reruns; its output is written atomically
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: touchdown
          image: registry.example.com/touchdown:0.1.0
          resources:
            requests: { cpu: "2", memory: 1Gi }
            limits: { cpu: "2", memory: 1Gi }
          command: ["/bin/sh", "-c"]
          args:
            - >-
              touchdown batch --campaign dispersed-s2 --model 3d --samples 1000
              --threads 2 --quiet
              --shard "${JOB_COMPLETION_INDEX}/16"
              --rows "/results/shard-${JOB_COMPLETION_INDEX}.csv"
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: touchdown-results   # ReadWriteMany, shared by every pod
