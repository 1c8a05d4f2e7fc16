#!/usr/bin/env bash
# A one-node Slurm cluster on localhost with every file under one folder, for
# the sweep's Slurm test (see ../shared/DEPENDENCIES.md, "Slurm on one machine").
#   slurm_cluster.sh start DIR [PID]  starts munged, slurmctld and slurmd; prints SLURM_CONF=DIR/slurm.conf.
#                                     With PID, a watchdog stops them when that process ends (a
#                                     crashed test leaves no daemons behind).
#   slurm_cluster.sh stop DIR         stops the daemons started by `start DIR` (by their pid files)
# Runs as root, no cgroups, no accounting. Exit 77 (skip) when it cannot run here.
set -euo pipefail
action=${1:?start or stop}
dir=${2:?state folder}
watch_pid=${3:-}

# Running, and not a zombie waiting for a parent that is gone to reap it.
alive() { [[ -r /proc/$1/stat ]] && [[ $(sed 's/.*) //' "/proc/$1/stat" | cut -d' ' -f1) != Z ]]; }

stop_daemons() {
  local name pid
  # The watchdog itself runs `stop` when its process ends: not itself then.
  if [[ -s "$dir/watchdog.pid" && $(cat "$dir/watchdog.pid") != "$$" ]]; then
    kill -TERM "$(cat "$dir/watchdog.pid")" 2>/dev/null || true
  fi
  rm -f "$dir/watchdog.pid"
  for name in slurmd slurmctld munged; do
    [[ -s "$dir/$name.pid" ]] || continue
    pid=$(cat "$dir/$name.pid")
    kill -TERM "$pid" 2>/dev/null || continue
    for _ in $(seq 50); do alive "$pid" || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
    rm -f "$dir/$name.pid"
  done
}

if [[ $action == stop ]]; then
  stop_daemons
  exit 0
fi

[[ $(id -u) -eq 0 ]] || { echo "slurm_cluster: needs root (slurmd runs jobs as their user)"; exit 77; }
for tool in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$tool" >/dev/null || { echo "slurm_cluster: $tool not found; scripts/install-deps.sh installs slurm-wlm and munge"; exit 77; }
done

mkdir -p "$dir"/{munge,spool/ctld,spool/d,log}
chmod 755 "$dir" "$dir/munge"   # munged's clients must reach its socket
# Daemons get no terminal, no pipes and no inherited descriptors: a test
# harness waiting on its pipes would otherwise wait for them.
daemon() { setsid "$@" </dev/null >/dev/null 2>&1 & wait $!; }

head -c 1024 /dev/urandom >"$dir/munge/munge.key"
chmod 600 "$dir/munge/munge.key"
daemon munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
  --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed"
for _ in $(seq 50); do [[ -S "$dir/munge/munge.socket" ]] && break; sleep 0.1; done
[[ -S "$dir/munge/munge.socket" ]] || { echo "slurm_cluster: munged did not start:"; cat "$dir/log/munged.log"; exit 1; }

host=$(hostname -s)
cpus=$(nproc)
memory=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')
cat >"$dir/slurm.conf" <<CONF
ClusterName=aomtest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
SlurmctldPort=$((16817 + RANDOM % 1000))
SlurmdPort=$((17817 + RANDOM % 1000))
StateSaveLocation=$dir/spool/ctld
SlurmdSpoolDir=$dir/spool/d
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
ReturnToService=2
MpiDefault=none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
daemon slurmctld -f "$SLURM_CONF"
daemon slurmd -f "$SLURM_CONF" -N "$host"
for _ in $(seq 100); do
  state=$(sinfo -h -N -o %t 2>/dev/null || true)
  [[ $state == idle ]] && break
  sleep 0.1
done
if [[ ${state:-} != idle ]]; then
  echo "slurm_cluster: the node is '${state:-unreachable}', not idle; logs in $dir/log:"
  tail -n 20 "$dir"/log/*.log
  stop_daemons
  exit 1
fi
if [[ -n $watch_pid ]]; then
  setsid bash -c 'while kill -0 "$1" 2>/dev/null; do sleep 1; done; exec bash "$2" stop "$3"' \
    watchdog "$watch_pid" "$0" "$dir" </dev/null >/dev/null 2>&1 &
  echo $! >"$dir/watchdog.pid"
fi
echo "SLURM_CONF=$SLURM_CONF"
