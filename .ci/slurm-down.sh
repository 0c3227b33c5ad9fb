#!/usr/bin/env bash
# Stops the throw-away single-node Slurm cluster that .ci/slurm-up.sh started.
#
# Usage: .ci/slurm-down.sh STATE_DIR
#
# Slurm is a batch scheduler: "slurmctld" is the controller that queues jobs, "slurmd" is the per-machine
# daemon that runs them, and "munged" is the helper that signs the messages between them. slurm-up.sh
# wrote the process id of every daemon it started itself to STATE_DIR/pids, one per line; this script
# stops exactly those processes and nothing else (a munged that was already running before slurm-up.sh,
# for instance, is not in the file and is left alone).
#
# It is safe to run at any time: when nothing is running, or STATE_DIR does not exist, it does nothing.
# The log files in STATE_DIR are kept for inspection. It exits 0 unless it is called wrongly.
set -euo pipefail

if [[ $# -ne 1 || -z "$1" ]]; then
    echo "usage: $0 STATE_DIR" >&2
    exit 2
fi
state_dir="$1"
pids_file="$state_dir/pids"

if [[ ! -f "$pids_file" ]]; then
    echo "slurm-down: nothing to stop ($pids_file does not exist)"
    exit 0
fi

# Is process $1 alive, and one of the daemons slurm-up.sh starts? It must exist and not be a "zombie"
# (a process that has exited but was not yet collected), and its name is checked as well: after a
# reboot, or a crash long ago, a recorded process id may belong to an unrelated process.
alive() {
    local comm state
    comm=$(cat "/proc/$1/comm" 2>/dev/null) || return 1
    state=$(awk '{print $3}' "/proc/$1/stat" 2>/dev/null) || return 1
    [[ "$state" != Z && "$comm" =~ ^(munged|slurmctld|slurmd)$ ]]
}

# The process ids recorded by slurm-up.sh (blank or non-numeric lines are ignored).
mapfile -t pids < <(grep -E '^[0-9]+$' "$pids_file" || true)

# First, cancel any job still queued or running, while the controller is still up, so that the job
# processes (run by "slurmstepd", which slurmd starts and which outlives it) end as well.
if [[ -f "$state_dir/slurm.conf" ]] && command -v scancel >/dev/null; then
    export SLURM_CONF="$state_dir/slurm.conf"
    for pid in "${pids[@]}"; do
        if alive "$pid" && [[ "$(cat "/proc/$pid/comm")" == slurmctld ]]; then
            if timeout 5 scancel --partition=ci >/dev/null 2>&1; then
                # Give the cancelled jobs up to 10 s to finish.
                for _ in $(seq 10); do
                    left=$(timeout 5 squeue -h -p ci 2>/dev/null | wc -l) || left=0
                    [[ "$left" -eq 0 ]] && break
                    sleep 1
                done
            fi
            break
        fi
    done
fi

# Ask the recorded processes to stop (TERM), in reverse start order: slurmd, then slurmctld, then munged.
for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    pid="${pids[i]}"
    if alive "$pid"; then
        echo "slurm-down: stopping $(cat "/proc/$pid/comm" 2>/dev/null || echo '?') (pid $pid)"
        kill -TERM "$pid" 2>/dev/null || true
    fi
done

# Wait up to 10 s for them to exit; whatever is still alive then is killed outright (KILL).
for _ in $(seq 20); do
    still=()
    for pid in "${pids[@]}"; do alive "$pid" && still+=("$pid"); done
    [[ ${#still[@]} -eq 0 ]] && break
    sleep 0.5
done
for pid in "${pids[@]}"; do
    if alive "$pid"; then
        echo "slurm-down: pid $pid did not stop after TERM, sending KILL"
        kill -KILL "$pid" 2>/dev/null || true
    fi
done

# Job processes left over, e.g. when the controller had already died and the jobs could not be
# cancelled: each job step runs under a "slurmstepd" process, which slurmd starts but which is not its
# child and outlives it. Those of this cluster are recognised by what they have open (this cluster's
# slurmd log, in STATE_DIR); each is killed together with all the processes of the job under it.
abs_state_dir=$(cd "$state_dir" && pwd -P)
descendants() { # prints the process ids of all descendants of process $1
    local child
    for child in $(ps -o pid= --ppid "$1" 2>/dev/null); do
        echo "$child"
        descendants "$child"
    done
}
holds_state_file() { # does process $1 have a file in STATE_DIR open?
    local fd
    for fd in "/proc/$1/fd/"*; do
        [[ "$(readlink "$fd" 2>/dev/null)" == "$abs_state_dir"/* ]] && return 0
    done
    return 1
}
for proc in /proc/[0-9]*; do
    stepd=${proc#/proc/}
    [[ "$(cat "$proc/comm" 2>/dev/null)" == slurmstepd ]] || continue
    if holds_state_file "$stepd"; then
        mapfile -t victims < <(echo "$stepd"; descendants "$stepd")
        echo "slurm-down: killing leftover job step process $stepd and its job processes (${victims[*]})"
        kill -KILL "${victims[@]}" 2>/dev/null || true
    fi
done

# The environment file says "this cluster is usable"; it no longer is.
rm -f "$state_dir/env"
rm -f "$pids_file"
echo "slurm-down: stopped (logs kept in $state_dir)"
exit 0
