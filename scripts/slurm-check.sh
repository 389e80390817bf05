#!/bin/bash
# Checks `cll sweep --slurm` on a real scheduler (not part of CI). On a Debian machine, as root:
# installs slurm-wlm and munge with apt if missing, starts a single-node cluster on this host
# (munged, slurmctld and slurmd with a configuration of their own in $WORK, one partition),
# submits the script `cll sweep --slurm` prints for a small sweep, waits for the array and its
# table job, and checks that the union of the shard files equals the sweep run unsharded and
# that `cll report` reads them. Stops the daemons it started.
#
#   scripts/slurm-check.sh [path/to/cll]     (default: target/release/cll, else target/debug/cll)
set -euo pipefail

CLL=${1:-}
if [ -z "$CLL" ]; then
  if [ -x target/release/cll ]; then CLL=target/release/cll; else CLL=target/debug/cll; fi
fi
CLL=$(realpath "$CLL")
WORK=${WORK:-/tmp/cll-slurm-check}
[ "$(id -u)" = 0 ] || { echo "slurm-check: run as root (it starts munged, slurmctld and slurmd)" >&2; exit 2; }
[ -x "$CLL" ] || { echo "slurm-check: no cll binary at $CLL (cargo build first)" >&2; exit 2; }
if [ -e "$WORK" ]; then echo "slurm-check: $WORK exists; remove it or set WORK" >&2; exit 2; fi

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge
fi

mkdir -p "$WORK"/{spool/ctld,spool/d,run,log,munge}
started=()
stop() {
  for pid in "${started[@]}"; do kill "$pid" 2>/dev/null || true; done
}
trap stop EXIT

# munge: a key and a socket of this check's own.
chown munge:munge "$WORK/munge"
runuser -u munge -- mungekey --create --keyfile="$WORK/munge/munge.key"
runuser -u munge -- munged --force --key-file="$WORK/munge/munge.key" --socket="$WORK/munge/munge.socket" \
  --pid-file="$WORK/munge/munged.pid" --log-file="$WORK/munge/munged.log" --seed-file="$WORK/munge/seed"
started+=("$(cat "$WORK/munge/munged.pid")")

host=$(hostname -s)
node=$(slurmd -C | head -1)
export SLURM_CONF="$WORK/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=cllcheck
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$WORK/munge/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
StateSaveLocation=$WORK/spool/ctld
SlurmdSpoolDir=$WORK/spool/d
SlurmctldPidFile=$WORK/run/slurmctld.pid
SlurmdPidFile=$WORK/run/slurmd.pid
SlurmctldLogFile=$WORK/log/slurmctld.log
SlurmdLogFile=$WORK/log/slurmd.log
$node State=UNKNOWN
PartitionName=check Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF"
for _ in $(seq 50); do [ -s "$WORK/run/slurmctld.pid" ] && break; sleep 0.2; done
started+=("$(cat "$WORK/run/slurmctld.pid")")
slurmd -f "$SLURM_CONF"
for _ in $(seq 50); do [ -s "$WORK/run/slurmd.pid" ] && break; sleep 0.2; done
started+=("$(cat "$WORK/run/slurmd.pid")")
for _ in $(seq 60); do sinfo -h -o %t 2>/dev/null | grep -q idle && break; sleep 1; done
echo "== sinfo"
sinfo

cd "$WORK"
export PATH="$(dirname "$CLL"):$PATH"
grid=(lotz-8 --grid ltm_probability=0,0.5 --grid memory=ll,cll --runs 4 --episodes 6)
echo "== cll sweep ${grid[*]} --out sweep --slurm --array-size 3 > sweep.sh"
cll sweep "${grid[@]}" --out sweep --slurm --array-size 3 > sweep.sh
echo "== bash sweep.sh"
bash sweep.sh
for _ in $(seq 300); do [ -z "$(squeue -h)" ] && break; sleep 1; done
echo "== files the array wrote"
ls sweep
echo "== the unsharded sweep, run here"
cll sweep "${grid[@]}" --out whole 2>&1 | tail -1
status=0
for point in whole/point-*.jsonl; do
  name=$(basename "$point" .jsonl)
  if cmp -s <(sort "$point") <(cat sweep/"$name".shard-*-of-3.jsonl | sort); then
    echo "$name: union of 3 shards == unsharded ($(wc -l < "$point") runs)"
  else
    echo "$name: shards differ from the unsharded sweep" >&2
    status=1
  fi
done
echo "== sweep/table.md (written by the table job)"
cat sweep/table.md
echo "== cll report sweep/point-4.shard-*.jsonl (first lines)"
cll report sweep/point-4.shard-*.jsonl | head -12
exit $status
