# A pod that holds the shared volume open, to copy the problem file in and the report out:
#   kubectl apply -f deploy/kubernetes/loader-pod.yaml
#   kubectl wait --for=condition=Ready pod/flapsynth-loader
#   kubectl exec flapsynth-loader -- mkdir -p /data/run
#   kubectl cp problems/seed003_single_crank.toml flapsynth-loader:/data/run/problem.toml
#   ... (the shard and merge jobs) ...
#   kubectl cp flapsynth-loader:/data/run/reports ./reports
#   kubectl delete pod flapsynth-loader
apiVersion: v1
kind: Pod
metadata:
  name: flapsynth-loader
  labels:
    app.kubernetes.io/name: flapsynth
    app.kubernetes.io/component: loader
spec:
  securityContext:
    runAsUser: 10001
    runAsGroup: 10001
    fsGroup: 10001
  containers:
    - name: loader
      image: flapsynth:0.1.0
      imagePullPolicy: IfNotPresent
      command: ["sleep", "infinity"]
      resources:
        requests: {cpu: 50m, memory: 32Mi}
        limits: {cpu: 200m, memory: 64Mi}
      volumeMounts:
        - {name: data, mountPath: /data}
  volumes:
    - name: data
      persistentVolumeClaim:
        claimName: flapsynth-data
