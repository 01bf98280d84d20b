# The shards of one flapsynth study as an Indexed Job: pod I of N runs
#   flapsynth run $PROBLEM --shard I/N --out $SHARDS --threads <its CPU request>
# with I from JOB_COMPLETION_INDEX, and writes $SHARDS/<problem name>.shard-I-of-N.json on the
# shared volume. Exit 3 (the study ran; its reported design is infeasible) counts as the
# pod's success. Exit 2 (bad input) fails the whole Job at once: every shard would refuse
# the same file. Any other failure is retried twice for that index alone.
#
# N is written twice: in `completions` and in SHARD_COUNT. Keep them equal (at most 10000).
# $SHARDS must be empty or new for each study: the merge takes every shard exactly once.
#
#   kubectl apply -f deploy/kubernetes/job-shards.yaml
#   kubectl wait --for=condition=complete --timeout=2h job/flapsynth-shards
apiVersion: batch/v1
kind: Job
metadata:
  name: flapsynth-shards
  labels:
    app.kubernetes.io/name: flapsynth
    app.kubernetes.io/component: shards
spec:
  completionMode: Indexed
  completions: 10
  parallelism: 10
  backoffLimitPerIndex: 2
  maxFailedIndexes: 0
  activeDeadlineSeconds: 14400
  podFailurePolicy:
    rules:
      - action: FailJob
        onExitCodes:
          containerName: flapsynth
          operator: In
          values: [2]
  template:
    metadata:
      labels:
        app.kubernetes.io/name: flapsynth
        app.kubernetes.io/component: shards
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
            - {name: SHARD_COUNT, value: "10"}
            - {name: PROBLEM, value: /data/run/problem.toml}
            - {name: SHARDS, value: /data/run/shards}
            # The CPU request, rounded up to whole CPUs.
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
              mkdir -p "$SHARDS"
              status=0
              flapsynth run "$PROBLEM" --shard "$JOB_COMPLETION_INDEX/$SHARD_COUNT" \
                --out "$SHARDS" --threads "$THREADS" || status=$?
              if [ "$status" -eq 3 ]; then
                echo "shard $JOB_COMPLETION_INDEX/$SHARD_COUNT ran; the reported design is infeasible (exit 3)"
                exit 0
              fi
              exit "$status"
          resources:
            requests: {cpu: "2", memory: 2Gi}
            limits: {cpu: "2", memory: 4Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: flapsynth-data
