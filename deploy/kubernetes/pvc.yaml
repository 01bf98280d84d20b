# The volume every flapsynth pod shares: the problem file, the shards and the report folder.
# The shard pods may run on different nodes, so it must be mountable by many at once
# (ReadWriteMany: NFS, CephFS, a cloud file store); set storageClassName to such a class.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: flapsynth-data
  labels:
    app.kubernetes.io/name: flapsynth
spec:
  accessModes: ["ReadWriteMany"]
  # storageClassName: nfs-client
  resources:
    requests:
      storage: 1Gi
