#!/usr/bin/env bash
# A one-node Slurm cluster on this host for tests (`make test-slurm`): munged
# with its own key and socket, slurmctld and slurmd from a slurm.conf written
# into STATE_DIR (one node with this host's CPUs, one partition, no
# accounting, no cgroups). Needs root (the daemons run as root here) and
# Debian's slurm-wlm and munge (scripts/install-deps.sh slurm).
# Usage: one-node-cluster.sh start STATE_DIR   -> prints `export SLURM_CONF=...`
#        one-node-cluster.sh stop STATE_DIR
# Ports: SLURM_TEST_PORT (slurmctld, default 16817) and the next one (slurmd).
set -euo pipefail
CMD=${1:?usage: one-node-cluster.sh start|stop STATE_DIR}
STATE=$(realpath -m "${2:?STATE_DIR missing}")
PORT=${SLURM_TEST_PORT:-16817}
conf="$STATE/slurm.conf"
socket="$STATE/munge/munge.socket"

stop() {
  for name in slurmd slurmctld munged; do
    f="$STATE/$name.pid"
    if [ -f "$f" ]; then
      pid=$(cat "$f")
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -KILL "$pid" 2>/dev/null || true
      rm -f "$f"
    fi
  done
}

if [ "$CMD" = stop ]; then stop; exit 0; fi
[ "$CMD" = start ] || { echo "one-node-cluster: unknown command '$CMD' (start or stop)" >&2; exit 2; }
for p in munged mungekey slurmctld slurmd sinfo; do
  command -v "$p" >/dev/null || { echo "one-node-cluster: $p is missing (bash scripts/install-deps.sh slurm)" >&2; exit 3; }
done
[ "$(id -u)" -eq 0 ] || { echo "one-node-cluster: needs root" >&2; exit 3; }
mkdir -p "$STATE/munge" "$STATE/ctld" "$STATE/spool" "$STATE/log"
chmod 700 "$STATE/munge"
[ -f "$STATE/munge/munge.key" ] || mungekey --create --keyfile="$STATE/munge/munge.key" >/dev/null
munged --force --socket="$socket" --key-file="$STATE/munge/munge.key" --pid-file="$STATE/munged.pid" \
  --log-file="$STATE/log/munged.log" --seed-file="$STATE/munge/munge.seed"
host=$(hostname -s)
cpus=$(nproc)
cat > "$conf" <<CONF
ClusterName=asvtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/spool
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MaxArraySize=100001
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=asv Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$conf"
slurmctld -f "$conf"
slurmd -f "$conf"
for _ in $(seq 1 100); do
  state=$(sinfo -h -N -o %t 2>/dev/null | head -1)
  case "$state" in idle*|mix*|alloc*) echo "export SLURM_CONF=$conf"; exit 0 ;; esac
  sleep 0.2
done
echo "one-node-cluster: the node did not come up (sinfo: '${state:-no answer}'; logs in $STATE/log)" >&2
stop
exit 1
