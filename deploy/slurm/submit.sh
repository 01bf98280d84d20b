#!/usr/bin/env bash
# Submits a sharded flapsynth study to Slurm: an array of N shard tasks
# (flapsynth-array.sbatch) and the merge (flapsynth-merge.sbatch), which starts only when
# every shard task has succeeded (--dependency=afterok) and is cancelled if one fails.
#
#   deploy/slurm/submit.sh FILE N [SHARDS] [OUT]
#
#   FILE    the problem file
#   N       shard count, 1..=10000 (the cluster's MaxArraySize must be at least N)
#   SHARDS  directory for the shard files, empty or new     (default: shards)
#   OUT     directory the report folder OUT/<problem name>/ is written to (default: reports)
#
# Environment (each optional; an empty value keeps the job script's #SBATCH default):
#   FLAPSYNTH         the binary the jobs run (default: flapsynth on the jobs' PATH)
#   LOG_DIR           directory for the jobs' output files (default: logs)
#   PARTITION         partition for both jobs
#   CPUS_PER_TASK     CPUs of each shard task, passed to flapsynth as --threads (default 4)
#   MEM               memory of each shard task, e.g. 4G
#   TIME_LIMIT        time limit of each shard task, e.g. 02:00:00
#   MAX_PARALLEL      most shard tasks running at once (the array's %M)
#   MERGE_CPUS, MERGE_MEM, MERGE_TIME_LIMIT   the same for the merge job
#
# Prints the two job ids and the report folder's directory. Exit 2 on bad arguments.
set -euo pipefail

usage="usage: submit.sh FILE N [SHARDS] [OUT]"
if [ "$#" -lt 2 ] || [ "$#" -gt 4 ]; then
    echo "submit.sh: $usage" >&2
    exit 2
fi
script_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
file="$1"
count="$2"
shards="${3:-shards}"
out="${4:-reports}"
log_dir="${LOG_DIR:-logs}"
flapsynth="${FLAPSYNTH:-flapsynth}"

if [ ! -f "$file" ] || [ ! -r "$file" ]; then
    echo "submit.sh: FILE: $file is not a readable file" >&2
    exit 2
fi
if ! [[ "$count" =~ ^[0-9]{1,5}$ ]] || [ "$count" -lt 1 ] || [ "$count" -gt 10000 ]; then
    echo "submit.sh: N: '$count' is not a whole number 1..=10000" >&2
    exit 2
fi
for option in CPUS_PER_TASK MAX_PARALLEL MERGE_CPUS; do
    value="${!option:-}"
    if [ -n "$value" ] && ! [[ "$value" =~ ^[1-9][0-9]{0,3}$ ]]; then
        echo "submit.sh: $option: '$value' is not a whole number 1..=9999" >&2
        exit 2
    fi
done
# The merge needs each shard exactly once: refuse a directory holding another run's shards
# (nothing is deleted here).
if [ -d "$shards" ] && compgen -G "$shards/*.shard-*-of-*.json" >/dev/null; then
    echo "submit.sh: SHARDS: $shards already holds shard files; give an empty or new directory" >&2
    exit 2
fi
if command -v scontrol >/dev/null 2>&1; then
    max_array_size="$(scontrol show config 2>/dev/null | awk '$1 == "MaxArraySize" {print $3}')"
    if [[ "$max_array_size" =~ ^[0-9]+$ ]] && [ "$count" -gt "$max_array_size" ]; then
        echo "submit.sh: N: $count shards need MaxArraySize >= $count (the cluster has $max_array_size)" >&2
        exit 2
    fi
fi

# Absolute paths, so the jobs do not depend on their working directory.
mkdir -p -- "$shards" "$out" "$log_dir"
file="$(realpath -- "$file")"
shards="$(realpath -- "$shards")"
out="$(realpath -- "$out")"
log_dir="$(realpath -- "$log_dir")"
if [[ "$flapsynth" == */* ]]; then
    flapsynth="$(realpath -- "$flapsynth")"
fi
export FLAPSYNTH="$flapsynth"

array=(--array="0-$((count - 1))${MAX_PARALLEL:+%$MAX_PARALLEL}")
array+=(--output="$log_dir/flapsynth-shard-%A_%a.out")
merge=(--output="$log_dir/flapsynth-merge-%j.out")
if [ -n "${PARTITION:-}" ]; then
    array+=(--partition="$PARTITION")
    merge+=(--partition="$PARTITION")
fi
[ -z "${CPUS_PER_TASK:-}" ] || array+=(--cpus-per-task="$CPUS_PER_TASK")
[ -z "${MEM:-}" ] || array+=(--mem="$MEM")
[ -z "${TIME_LIMIT:-}" ] || array+=(--time="$TIME_LIMIT")
[ -z "${MERGE_CPUS:-}" ] || merge+=(--cpus-per-task="$MERGE_CPUS")
[ -z "${MERGE_MEM:-}" ] || merge+=(--mem="$MERGE_MEM")
[ -z "${MERGE_TIME_LIMIT:-}" ] || merge+=(--time="$MERGE_TIME_LIMIT")

# --parsable prints "jobid" or "jobid;cluster".
array_job="$(sbatch --parsable --export=ALL "${array[@]}" \
    "$script_dir/flapsynth-array.sbatch" "$file" "$count" "$shards")"
array_job="${array_job%%;*}"
merge_job="$(sbatch --parsable --export=ALL "${merge[@]}" \
    --dependency="afterok:$array_job" --kill-on-invalid-dep=yes \
    "$script_dir/flapsynth-merge.sbatch" "$shards" "$out")"
merge_job="${merge_job%%;*}"

echo "array job $array_job ($count shards into $shards)"
echo "merge job $merge_job (after every shard succeeds; report folder in $out)"
echo "logs in $log_dir"
