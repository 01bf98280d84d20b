#!/usr/bin/env bash
# Starts a single-node Slurm on this machine for trying the job scripts: munged, slurmctld
# and slurmd, run by hand (no systemd, no cgroups, no accounting), every file they use kept
# in one state directory. Prints the line that points Slurm's commands at it:
#
#   eval "$(deploy/slurm/local/start.sh)"    # sets SLURM_CONF
#   sbatch --array=0-2 --wrap 'echo $SLURM_ARRAY_TASK_ID'
#   deploy/slurm/local/stop.sh
#
# Needs Debian's slurm-wlm and munge packages and root (slurmd runs jobs as their user).
# Settings, each an environment variable with a default:
#   SLURM_LOCAL_DIR   state directory        ${TMPDIR:-/tmp}/flapsynth-slurm-local
#   SLURM_LOCAL_CPUS  CPUs of the one node   2
#   SLURMCTLD_PORT    controller port        6817
#   SLURMD_PORT       node daemon port       6818
set -euo pipefail

state_dir="${SLURM_LOCAL_DIR:-${TMPDIR:-/tmp}/flapsynth-slurm-local}"
cpus="${SLURM_LOCAL_CPUS:-2}"
ctld_port="${SLURMCTLD_PORT:-6817}"
slurmd_port="${SLURMD_PORT:-6818}"
node="$(hostname -s)"

for program in munged slurmctld slurmd scontrol; do
    if ! command -v "$program" >/dev/null 2>&1; then
        echo "start.sh: $program not found (apt-get install -y slurm-wlm munge)" >&2
        exit 1
    fi
done
if [ -e "$state_dir/slurmctld.pid" ] || [ -e "$state_dir/munged.pid" ]; then
    echo "start.sh: $state_dir already holds a running trial; run stop.sh first" >&2
    exit 1
fi

mkdir -p "$state_dir"
chmod 0700 "$state_dir"
mkdir -p "$state_dir/munge" "$state_dir/ctld" "$state_dir/spool" "$state_dir/log"
chmod 0700 "$state_dir/munge"

# Memory the node offers jobs: what the machine has, less 1 GiB for everything else.
total_mib=$(($(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024))
real_memory=$((total_mib > 2048 ? total_mib - 1024 : total_mib))

socket="$state_dir/munge/munge.socket"
cat >"$state_dir/slurm.conf" <<CONF
# Single-node trial written by deploy/slurm/local/start.sh.
ClusterName=flapsynth-local
SlurmctldHost=$node
SlurmUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$state_dir/ctld
SlurmdSpoolDir=$state_dir/spool
SlurmctldPidFile=$state_dir/slurmctld.pid
SlurmdPidFile=$state_dir/slurmd.pid
SlurmctldLogFile=$state_dir/log/slurmctld.log
SlurmdLogFile=$state_dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MaxArraySize=10001
DefMemPerCPU=1024
NodeName=$node CPUs=$cpus RealMemory=$real_memory State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF

# A key of this trial's own, so the machine's /etc/munge is left as it is.
if [ ! -e "$state_dir/munge/munge.key" ]; then
    (umask 077 && head -c 1024 /dev/urandom >"$state_dir/munge/munge.key")
fi

munged --force \
    --socket="$socket" \
    --key-file="$state_dir/munge/munge.key" \
    --pid-file="$state_dir/munged.pid" \
    --log-file="$state_dir/log/munged.log" \
    --seed-file="$state_dir/munge/munged.seed"

export SLURM_CONF="$state_dir/slurm.conf"
slurmctld
slurmd

# The controller answers within a few seconds, and the node registers soon after.
for _ in $(seq 1 30); do
    if scontrol ping >/dev/null 2>&1 \
        && sinfo --noheader --nodes="$node" --format=%t 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then
        echo "export SLURM_CONF=$(printf '%q' "$SLURM_CONF")"
        exit 0
    fi
    sleep 1
done
echo "start.sh: Slurm did not come up within 30 s; logs in $state_dir/log" >&2
exit 1
