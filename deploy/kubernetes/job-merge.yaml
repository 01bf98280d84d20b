# The merge of one flapsynth study's shards, run once the Indexed Job is complete:
#   flapsynth merge $SHARDS --out $OUT --threads <its CPU request>
# checks that every shard 0..N-1 is there exactly once and writes $OUT/<problem name>/, the
# same bytes as an unsharded run. Exit 3 (the reported design is infeasible; the report is
# written) counts as success.
#
#   kubectl wait --for=condition=complete --timeout=2h job/flapsynth-shards \
#     && kubectl apply -f deploy/kubernetes/job-merge.yaml
#   kubectl wait --for=condition=complete --timeout=30m job/flapsynth-merge
apiVersion: batch/v1
kind: Job
metadata:
  name: flapsynth-merge
  labels:
    app.kubernetes.io/name: flapsynth
    app.kubernetes.io/component: merge
spec:
  completions: 1
  parallelism: 1
  backoffLimit: 1
  activeDeadlineSeconds: 3600
  template:
    metadata:
      labels:
        app.kubernetes.io/name: flapsynth
        app.kubernetes.io/component: merge
    spec:
      restartPolicy: Never
      securityContext:
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
      containers:
        - name: flapsynth
          image: flapsynth:0.1.0
          imagePullPolicy: IfNotPresent
          env:
            - {name: SHARDS, value: /data/run/shards}
            - {name: OUT, value: /data/run/reports}
            - name: THREADS
              valueFrom:
                resourceFieldRef:
                  containerName: flapsynth
                  resource: requests.cpu
                  divisor: "1"
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              status=0
              flapsynth merge "$SHARDS" --out "$OUT" --threads "$THREADS" || status=$?
              if [ "$status" -eq 3 ]; then
                echo "merged; the reported design is infeasible (exit 3)"
                exit 0
              fi
              exit "$status"
          resources:
            requests: {cpu: "1", memory: 1Gi}
            limits: {cpu: "1", memory: 2Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: flapsynth-data
