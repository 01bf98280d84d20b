#!/usr/bin/env bash
# Merges the shards of a flapsynth study into its report folder:
#   flapsynth merge SHARDS --out OUT --threads <cpus of the job>
# which checks that every shard 0..N-1 is there exactly once and writes OUT/<problem name>/,
# the same bytes as an unsharded `flapsynth run FILE --out OUT`. Exit 3 (the reported design
# is infeasible; the report is written) is counted as success.
#
#   sbatch --dependency=afterok:<array job id> flapsynth-merge.sbatch SHARDS OUT
#
# Arguments (or environment variables of the same meaning):
#   SHARDS  the shard directory    (FLAPSYNTH_SHARDS, default shards)
#   OUT     the report directory   (FLAPSYNTH_OUT, default reports)
#   FLAPSYNTH  the binary          (default: flapsynth on PATH)
#SBATCH --job-name=flapsynth-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=00:30:00
#SBATCH --output=flapsynth-merge-%j.out
set -euo pipefail

SHARDS="${1:-${FLAPSYNTH_SHARDS:-shards}}"
OUT="${2:-${FLAPSYNTH_OUT:-reports}}"
FLAPSYNTH="${FLAPSYNTH:-flapsynth}"
THREADS="${SLURM_CPUS_PER_TASK:-1}"

status=0
"$FLAPSYNTH" merge "$SHARDS" --out "$OUT" --threads "$THREADS" || status=$?
if [ "$status" -eq 3 ]; then
    echo "flapsynth-merge: merged; the reported design is infeasible (exit 3)"
    exit 0
fi
exit "$status"
