#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for compare's --executor slurm and its tests:
#   scripts/slurm-local.sh start|stop|status|env
# slurmctld and slurmd on localhost with their own munge daemon and key, no cgroups
# (proctrack/linuxproc, task/none), no accounting database (accounting_storage/none: sacct has
# nothing to read; compare takes task states from squeue and the files its tasks leave in the
# case folders). Everything lives in one folder, SILOSCOPE_SLURM_DIR (default
# /tmp/siloscope-slurm): slurm.conf, the munge key and socket, state, spool, logs.
# The client commands find the cluster through SLURM_CONF; `eval "$(scripts/slurm-local.sh env)"`
# sets it in a shell. Needs root (slurmd starts the tasks as their owner) and Debian's slurm-wlm
# and munge.
set -euo pipefail
mode=${1:-status}
dir=${SILOSCOPE_SLURM_DIR:-/tmp/siloscope-slurm}
conf=$dir/slurm.conf
node=localhost

# Waits up to $2 seconds for command $1 (a function) to succeed.
wait_for() {
  local i
  for ((i = 0; i < $2 * 10; ++i)); do
    if "$1"; then return 0; fi
    sleep 0.1
  done
  return 1
}
node_idle() { SLURM_CONF=$conf sinfo -h -N -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)'; }
controller_up() { SLURM_CONF=$conf scontrol ping 2>/dev/null | grep -q UP; }

stop_pid() {
  local file=$1
  [ -f "$file" ] || return 0
  local pid
  pid=$(cat "$file")
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill "$pid"
    for ((i = 0; i < 100; ++i)); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
  fi
  rm -f "$file"
}

case "$mode" in
  start)
    for tool in slurmctld slurmd munged mungekey sinfo; do
      command -v "$tool" >/dev/null || [ -x "/usr/sbin/$tool" ] ||
        { echo "slurm-local: $tool not found: install slurm-wlm and munge (scripts/setup.sh does)" >&2; exit 1; }
    done
    [ "$(id -u)" -eq 0 ] || { echo "slurm-local: must run as root (slurmd starts tasks as their owner)" >&2; exit 1; }
    if [ -f "$dir/slurmctld.pid" ] && controller_up; then echo "slurm-local: already running ($conf)"; exit 0; fi
    mkdir -p "$dir"/{state,spool,log,munge}
    # munged wants its socket folder searchable by all; the key itself is 0600.
    chmod 755 "$dir/munge"
    [ -f "$dir/munge/munge.key" ] || mungekey -c -k "$dir/munge/munge.key" >/dev/null
    cpus=$(nproc)
    memory=$(awk '/MemTotal/ { print int($2 / 1024 * 0.8) }' /proc/meminfo)
    cat >"$conf" <<EOF
# Written by scripts/slurm-local.sh: one node, this machine.
ClusterName=siloscope-local
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=${SILOSCOPE_SLURMCTLD_PORT:-6817}
SlurmdPort=${SILOSCOPE_SLURMD_PORT:-6818}
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
# cred_expire also delays a requeued task (default 120 s); the tests requeue.
AuthInfo=socket=$dir/munge/munge.socket,cred_expire=10
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/log/jobcomp.txt
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
JobRequeue=1
MinJobAge=600
KillWait=30
SchedulerType=sched/backfill
# A requeued task waits for its begin time; look for it every 2 s, not every minute.
SchedulerParameters=sched_interval=2,bf_interval=2
NodeName=$node NodeAddr=127.0.0.1 NodeHostname=$(hostname) CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
    munged --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
      --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" \
      --seed-file="$dir/munge/munge.seed" --force
    slurmctld -f "$conf" || { echo "slurm-local: slurmctld failed, see $dir/log/slurmctld.log" >&2; exit 1; }
    wait_for controller_up 20 || { echo "slurm-local: slurmctld did not come up, see $dir/log/slurmctld.log" >&2; exit 1; }
    slurmd -f "$conf" -N "$node" || { echo "slurm-local: slurmd failed, see $dir/log/slurmd.log" >&2; exit 1; }
    wait_for node_idle 30 || { echo "slurm-local: node did not come up, see $dir/log/slurmd.log" >&2; exit 1; }
    echo "slurm-local: up: 1 node, $cpus CPUs ($conf)"
    ;;
  stop)
    # Tasks still running are ended with the daemons; state is removed so a later start is clean.
    if controller_up; then SLURM_CONF=$conf scancel --user="$(id -un)" 2>/dev/null || true; fi
    stop_pid "$dir/slurmd.pid"
    stop_pid "$dir/slurmctld.pid"
    stop_pid "$dir/munge/munged.pid"
    rm -rf "$dir/state" "$dir/spool"
    echo "slurm-local: stopped"
    ;;
  status)
    if controller_up; then
      echo "slurm-local: up ($conf)"
      SLURM_CONF=$conf sinfo
    else
      echo "slurm-local: not running"
      exit 1
    fi
    ;;
  env) echo "export SLURM_CONF=$(printf %q "$conf")" ;;
  *) echo "usage: $0 start|stop|status|env" >&2; exit 2 ;;
esac
