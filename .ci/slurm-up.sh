#!/usr/bin/env bash
# Starts a throw-away, single-node Slurm cluster on this machine, for tests that submit real batch jobs.
#
# Usage: .ci/slurm-up.sh STATE_DIR        (STATE_DIR: an absolute path; created if missing)
#        source STATE_DIR/env             (then sbatch, squeue, scontrol, ... talk to this cluster)
#        .ci/slurm-down.sh STATE_DIR      (stops everything this script started)
#
# Background for readers who do not know Slurm. Slurm is a batch scheduler made of three daemons:
#   - munged     signs and checks the messages the other two exchange (a shared secret key in
#                /etc/munge/munge.key proves that a message comes from this machine);
#   - slurmctld  the controller: it holds the queue and decides where and when each job runs;
#   - slurmd     the node daemon: it runs the jobs the controller hands it, on this machine.
# The commands sbatch (submit), squeue (list queued/running jobs), scontrol (inspect), scancel (cancel)
# and sinfo (list nodes) find the controller through the configuration file named by $SLURM_CONF.
#
# What this script does:
#   1. installs the Debian packages slurm-wlm and munge if the programs are missing (needs root);
#   2. writes STATE_DIR/slurm.conf (and, for Slurm 24.05 or later, STATE_DIR/cgroup.conf): one node
#      called "ci-node" with every CPU of this machine, in one partition (queue) called "ci", and no
#      job accounting;
#   3. starts munged (unless one is already running), slurmctld and slurmd, and writes the process id
#      of each daemon it started to STATE_DIR/pids, so that slurm-down.sh stops exactly those;
#   4. waits until the node reports "idle" (ready for jobs); on a timeout or any other failure it
#      prints the end of the logs, stops whatever it started (via slurm-down.sh) and exits non-zero;
#   5. writes STATE_DIR/env, which sets SLURM_CONF and CAPILLARY_TEST_SLURM=1.
# Logs, pid files and Slurm's own state all live in STATE_DIR; nothing under /etc is changed except
# that the munge key is created if it does not exist yet. Refuses to start if a Slurm controller or
# node daemon is already running on this machine (started by this script or otherwise).
set -euo pipefail

if [[ $# -ne 1 || "$1" != /* ]]; then
    echo "usage: $0 STATE_DIR   (STATE_DIR must be an absolute path)" >&2
    exit 2
fi
state_dir="${1%/}"
here="$(cd "$(dirname "$0")" && pwd)"
started_at=$(date +%s.%N)
conf="$state_dir/slurm.conf"
pids_file="$state_dir/pids"
node=ci-node # the Slurm name of the node; deliberately not the host name, see SlurmctldHost below

log() { echo "slurm-up: $*"; }

# Is process $1 one of the daemons this script starts, and alive? (A process id in an old pids file
# may meanwhile belong to an unrelated process; a "zombie" has exited but was not yet collected.)
daemon_alive() {
    local comm state
    comm=$(cat "/proc/$1/comm" 2>/dev/null) || return 1
    state=$(awk '{print $3}' "/proc/$1/stat" 2>/dev/null) || return 1
    [[ "$state" != Z && "$comm" =~ ^(munged|slurmctld|slurmd)$ ]]
}
die() {
    echo "slurm-up: error: $*" >&2
    exit 1
}

# ---- 0. Refuse to start a second cluster next to a running one.
# Two controllers would fight over the same network ports (6817 and 6818), so this is checked before
# anything is touched; in particular a failure here does not stop the cluster that is already running.
if [[ -f "$pids_file" ]]; then
    while read -r pid; do
        if [[ "$pid" =~ ^[0-9]+$ ]] && daemon_alive "$pid"; then
            die "a Slurm started by this script is already running from $state_dir (pid $pid);" \
                "run .ci/slurm-down.sh $state_dir first, or just 'source $state_dir/env' to use it"
        fi
    done <"$pids_file"
    rm -f "$pids_file" # left over from a run that was not stopped cleanly; none of its processes is alive
fi
for daemon in slurmctld slurmd; do
    for pid in $(pgrep -x "$daemon" || true); do
        if daemon_alive "$pid"; then
            die "$daemon is already running (pid $pid) but was not started from $state_dir;" \
                "stop it first (two clusters on one machine would collide on the same ports)"
        fi
    done
done

# ---- 1. Install Slurm and munge if needed (Debian packages; about 15-35 s).
missing=()
for prog in sbatch slurmctld slurmd munged; do command -v "$prog" >/dev/null || missing+=("$prog"); done
if [[ ${#missing[@]} -gt 0 ]]; then
    log "installing slurm-wlm and munge (missing: ${missing[*]})"
    [[ $(id -u) -eq 0 ]] || die "installing packages needs root"
    install=(apt-get install -y -q --no-install-recommends slurm-wlm munge)
    # Try without refreshing the package lists first (faster); refresh them only if that fails.
    if ! DEBIAN_FRONTEND=noninteractive "${install[@]}"; then
        log "install failed; refreshing the package lists (apt-get update) and retrying"
        apt-get update -q
        DEBIAN_FRONTEND=noninteractive "${install[@]}"
    fi
fi
slurm_version=$(slurmd -V | awk '{print $2}') # "slurm 22.05.8" -> "22.05.8"
log "Slurm $slurm_version"

# ---- From here on, any failure stops what was started and shows the logs.
on_exit() {
    local status=$?
    [[ $status -eq 0 ]] && return 0
    trap - EXIT
    echo "slurm-up: FAILED (exit status $status); the end of each log follows" >&2
    for f in "$state_dir"/slurmctld.log "$state_dir"/slurmd.log "$state_dir"/munge/munged.log "$state_dir"/*.out; do
        [[ -f "$f" ]] || continue
        echo "----- $f (last 30 lines)" >&2
        tail -n 30 "$f" >&2 || true
    done
    "$here/slurm-down.sh" "$state_dir" >&2 || true
    exit "$status"
}
trap on_exit EXIT

# ---- 2. Write the configuration.
# Slurm's saved state (queue, job records) and spool directory are wiped: each start is a fresh
# cluster. The previous run's logs are kept one generation back as *.log.1.
mkdir -p "$state_dir"
rm -rf "$state_dir/state" "$state_dir/spool"
mkdir -p "$state_dir/state" "$state_dir/spool"
for f in "$state_dir"/*.log "$state_dir"/*.out "$state_dir"/munge/*.log; do
    [[ -f "$f" ]] && mv -f "$f" "$f.1"
done
rm -f "$state_dir/env"

# The node's memory, in MB, as Slurm should believe it: 90 % of the machine's total memory. slurmd
# refuses a node that claims more memory than it really has, so this errs on the low side.
mem_total_kb=$(awk '/^MemTotal:/ {print $2}' /proc/meminfo)
real_memory_mb=$((mem_total_kb * 9 / 10 / 1024))
cpus=$(nproc)
ctl_host=$(hostname -s)

cat >"$conf" <<EOF
# Written by .ci/slurm-up.sh: a throw-away single-node Slurm cluster for CI. Edits are lost on restart.
ClusterName=capillary-ci
# The controller runs on this machine. slurmctld only starts if this name is the machine's own short
# host name; the address in brackets spares the client commands a DNS lookup of that name.
SlurmctldHost=$ctl_host(127.0.0.1)
# Both daemons run as root (a CI machine has no "slurm" service user to spare). Jobs run as the user
# who submitted them, which in CI is usually root as well; Slurm allows that by default.
SlurmUser=root
SlurmdUser=root
# Messages between the daemons and the commands are signed by munged.
AuthType=auth/munge
CredType=cred/munge
# No cgroups: processes of a job are tracked through /proc, and jobs are not confined to their CPUs.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
# No accounting database: finished jobs are only visible (scontrol show job) for MinJobAge seconds.
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
# Hand out single cores, so several one-CPU jobs can run side by side on the node.
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MailProg=/bin/true
# A node that was down comes back by itself as soon as its slurmd registers again.
ReturnToService=2
# Where the daemons keep their state, process ids and logs: all inside STATE_DIR.
StateSaveLocation=$state_dir/state
SlurmdSpoolDir=$state_dir/spool
SlurmctldPidFile=$state_dir/slurmctld.pid
SlurmdPidFile=$state_dir/slurmd.pid
SlurmctldLogFile=$state_dir/slurmctld.log
SlurmdLogFile=$state_dir/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# The one node: this machine, reached on the loopback address. Its Slurm name ("$node") is independent
# of the host name; slurmd is told which node it is with "-N $node".
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$real_memory_mb State=UNKNOWN
# A job asking for more than the node has (say 4 CPUs of 2) is refused by sbatch at once, instead of
# waiting in the queue forever (Reason=PartitionConfig).
EnforcePartLimits=ALL
# The one partition (queue), the default for every job, without a time limit.
PartitionName=ci Nodes=$node Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF

# cgroup.conf (read from the directory of slurm.conf) configures Slurm's use of Linux control groups.
# Slurm 22.05 (Debian 12) does not read it with the plugins chosen above, and starts fine without it.
# Slurm 24.05 and later (Debian 13) may set up control groups in slurmd whatever the plugins, which
# fails on machines without usable cgroups; there "CgroupPlugin=disabled" (new in 24.05) turns that off.
rm -f "$state_dir/cgroup.conf"
if [[ "$(printf '%s\n' 24.05 "$slurm_version" | sort -V | head -n 1)" == 24.05 ]]; then
    cat >"$state_dir/cgroup.conf" <<EOF
# Written by .ci/slurm-up.sh: this cluster does not use control groups (see slurm.conf).
CgroupPlugin=disabled
EOF
fi

export SLURM_CONF="$conf"

# Records a process id in STATE_DIR/pids, for slurm-down.sh.
record_pid() { echo "$1" >>"$pids_file"; }

# Waits up to $2 seconds for the pid file $1 of a daemon that puts itself in the background, and
# prints the process id it contains.
wait_pid_file() {
    local file="$1" secs="$2" i pid
    for ((i = 0; i < secs * 10; i++)); do
        if [[ -s "$file" ]]; then
            pid=$(tr -dc '0-9' <"$file")
            if [[ -n "$pid" ]] && daemon_alive "$pid"; then
                echo "$pid"
                return 0
            fi
        fi
        sleep 0.1
    done
    return 1
}

# ---- 3a. munged, the message-signing daemon (shared with anything else on the machine using munge).
if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    log "munged is already running; using it"
else
    # munged refuses to run unless its key and directories belong to the user it runs as, and the
    # Debian package gives them to the user "munge"; so it is run as that user, as Debian itself does.
    # (Without such a user, as on a hand-built munge, it runs as root.)
    if id munge >/dev/null 2>&1; then
        munge_user=munge
        as_munge=(setpriv --reuid=munge --regid=munge --init-groups)
    else
        munge_user=root
        as_munge=()
    fi
    # The secret key. The Debian package normally creates it; make one if it does not exist.
    if [[ ! -s /etc/munge/munge.key ]]; then
        log "creating /etc/munge/munge.key"
        mkdir -p /etc/munge
        if command -v mungekey >/dev/null; then
            mungekey --create --keyfile=/etc/munge/munge.key
        elif command -v create-munge-key >/dev/null; then
            create-munge-key -f
        else
            dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
        fi
        chown "$munge_user:" /etc/munge /etc/munge/munge.key
        chmod 0700 /etc/munge
        chmod 0400 /etc/munge/munge.key
    fi
    # The directory of munged's socket, where the clients look for it (/run/munge/munge.socket.2);
    # /run is emptied at boot, and without systemd nobody else recreates it.
    mkdir -p /run/munge
    chown "$munge_user:" /run/munge
    chmod 0755 /run/munge
    # munged's own pid file and log, in a directory of STATE_DIR that its user may write to.
    mkdir -p "$state_dir/munge"
    chown "$munge_user:" "$state_dir/munge"
    chmod 0700 "$state_dir/munge"
    rm -f "$state_dir/munge/munged.pid"
    "${as_munge[@]}" munged --pid-file="$state_dir/munge/munged.pid" \
        --log-file="$state_dir/munge/munged.log" </dev/null || die "munged did not start"
    pid=$(wait_pid_file "$state_dir/munge/munged.pid" 10) || die "munged did not write its pid file"
    record_pid "$pid"
    log "started munged (pid $pid, as user $munge_user)"
    for _ in $(seq 50); do
        munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
        sleep 0.1
    done
    munge -n | unmunge >/dev/null || die "munged is running but does not answer"
fi

# ---- 3b. slurmctld, the controller, then slurmd, the node daemon. Both put themselves in the
# background and write their pid files; "-f" names the configuration explicitly.
rm -f "$state_dir/slurmctld.pid" "$state_dir/slurmd.pid"
slurmctld -f "$conf" </dev/null >"$state_dir/slurmctld.out" 2>&1 || die "slurmctld did not start"
pid=$(wait_pid_file "$state_dir/slurmctld.pid" 20) || die "slurmctld did not write its pid file"
record_pid "$pid"
log "started slurmctld (pid $pid)"

slurmd -f "$conf" -N "$node" </dev/null >"$state_dir/slurmd.out" 2>&1 || die "slurmd did not start"
pid=$(wait_pid_file "$state_dir/slurmd.pid" 20) || die "slurmd did not write its pid file"
record_pid "$pid"
log "started slurmd (pid $pid)"

# ---- 4. Wait until the node is "idle", i.e. registered with the controller and ready for jobs.
state=""
for ((i = 0; i < 90; i++)); do
    state=$(sinfo -h -n "$node" -o %T 2>/dev/null || true)
    [[ "$state" == idle ]] && break
    # Stop waiting as soon as a daemon has died, or the controller has rejected the node ("inval":
    # the node has fewer CPUs or less memory than slurm.conf says; "drain...": taken out of service).
    while read -r pid; do
        daemon_alive "$pid" || die "a daemon (pid $pid) exited during start-up"
    done <"$pids_file"
    if [[ "$state" =~ ^(inval|drain|drained|draining|fail|failing) ]]; then
        die "the node is '$state': $(sinfo -h -R -o '%E' 2>/dev/null || true)"
    fi
    sleep 1
done
[[ "$state" == idle ]] || die "the node did not become idle within 90 s (state: '${state:-none}')"

# ---- 5. The environment for the tests.
cat >"$state_dir/env" <<EOF
export SLURM_CONF=$conf
export CAPILLARY_TEST_SLURM=1
EOF

elapsed=$(awk -v a="$started_at" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}')
log "Slurm $slurm_version is up: node $node idle with $cpus CPUs and ${real_memory_mb} MB, partition ci"
log "start-up took ${elapsed} s; now run: source $state_dir/env"
