#!/usr/bin/env bash
# Stops the single-node trial that start.sh started: the slurmd, slurmctld and munged whose
# pid files are in its state directory, nothing else. Keeps the directory (its logs) unless
# --remove is given.
#   SLURM_LOCAL_DIR   state directory        ${TMPDIR:-/tmp}/flapsynth-slurm-local
set -euo pipefail

state_dir="${SLURM_LOCAL_DIR:-${TMPDIR:-/tmp}/flapsynth-slurm-local}"
remove=false
case "${1:-}" in
    "") ;;
    --remove) remove=true ;;
    *)
        echo "stop.sh: unknown option $1 (only --remove)" >&2
        exit 2
        ;;
esac

# Stops the process named in a pid file, if that process is still the daemon it names.
stop_daemon() {
    local name="$1" pid_file="$state_dir/$1.pid" pid
    [ -e "$pid_file" ] || return 0
    pid="$(cat "$pid_file")"
    if [[ "$pid" =~ ^[0-9]+$ ]] && [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ]; then
        kill "$pid"
        for _ in $(seq 1 50); do
            [ -e "/proc/$pid" ] || break
            sleep 0.1
        done
        if [ -e "/proc/$pid" ]; then
            echo "stop.sh: $name ($pid) still running after 5 s" >&2
            return 1
        fi
    fi
    rm -f "$pid_file"
}

stop_daemon slurmd
stop_daemon slurmctld
stop_daemon munged
if "$remove"; then
    # Only the trial's own directory, and only when it holds the configuration start.sh wrote.
    if [ -f "$state_dir/slurm.conf" ] && grep -q '^# Single-node trial written by deploy/slurm/local/start.sh' "$state_dir/slurm.conf"; then
        rm -rf -- "$state_dir"
    fi
fi
