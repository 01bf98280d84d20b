#!/usr/bin/env bash
# One shard of a flapsynth study per array task: task I of N runs
#   flapsynth run FILE --shard I/N --out SHARDS --threads <cpus of the task>
# and writes SHARDS/<problem name>.shard-I-of-N.json. Exit 3 (the study ran, and its reported
# design is infeasible) is counted as the task's success; any other non-zero exit fails it.
#
#   sbatch --array=0-9 flapsynth-array.sbatch problem.toml [N] [SHARDS]
#
# submit.sh submits this with the array, log files and resources set, and the merge after it.
# Arguments (or environment variables of the same meaning):
#   FILE    the problem file                         (FLAPSYNTH_FILE)
#   N       the shard count (FLAPSYNTH_SHARDS_COUNT; default: the array's task count,
#           when the array is 0-<N-1>)
#   SHARDS  the shard directory                      (FLAPSYNTH_SHARDS, default shards)
#   FLAPSYNTH  the binary                            (default: flapsynth on PATH)
# The #SBATCH lines below are defaults; sbatch's own command-line options override them.
#SBATCH --job-name=flapsynth-shard
#SBATCH --array=0-9
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4
#SBATCH --mem=4G
#SBATCH --time=02:00:00
#SBATCH --output=flapsynth-shard-%A_%a.out
set -euo pipefail

FILE="${1:-${FLAPSYNTH_FILE:-}}"
N="${2:-${FLAPSYNTH_SHARDS_COUNT:-}}"
SHARDS="${3:-${FLAPSYNTH_SHARDS:-shards}}"
FLAPSYNTH="${FLAPSYNTH:-flapsynth}"
THREADS="${SLURM_CPUS_PER_TASK:-1}"

if [ -z "$FILE" ]; then
    echo "flapsynth-array: no problem file (first argument or FLAPSYNTH_FILE)" >&2
    exit 2
fi
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
    echo "flapsynth-array: not an array task (submit with sbatch --array=0-<N-1>)" >&2
    exit 2
fi
# Without N, the array itself must be 0..N-1.
if [ -z "$N" ]; then
    if [ "${SLURM_ARRAY_TASK_MIN:-}" = 0 ] \
        && [ "${SLURM_ARRAY_TASK_MAX:-}" = $((${SLURM_ARRAY_TASK_COUNT:-0} - 1)) ]; then
        N="$SLURM_ARRAY_TASK_COUNT"
    else
        echo "flapsynth-array: no shard count (second argument or FLAPSYNTH_SHARDS_COUNT)," \
            "and the array is not 0-<N-1>" >&2
        exit 2
    fi
fi
if ! [[ "$N" =~ ^[0-9]{1,5}$ ]] || [ "$N" -lt 1 ] || [ "$N" -gt 10000 ]; then
    echo "flapsynth-array: shard count '$N' is not a whole number 1..=10000" >&2
    exit 2
fi
# A subset of the indices may be run again (sbatch --array=3,7 ... FILE N SHARDS), but each
# must be a shard of N.
if [ "$SLURM_ARRAY_TASK_ID" -ge "$N" ]; then
    echo "flapsynth-array: array index $SLURM_ARRAY_TASK_ID is not a shard of $N (0..=$((N - 1)))" >&2
    exit 2
fi

mkdir -p -- "$SHARDS"
status=0
"$FLAPSYNTH" run "$FILE" --shard "$SLURM_ARRAY_TASK_ID/$N" --out "$SHARDS" --threads "$THREADS" \
    || status=$?
if [ "$status" -eq 3 ]; then
    echo "flapsynth-array: shard $SLURM_ARRAY_TASK_ID/$N ran; the reported design is infeasible (exit 3)"
    exit 0
fi
exit "$status"
