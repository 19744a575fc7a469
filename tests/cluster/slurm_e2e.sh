#!/usr/bin/env bash
# The tiny study on a real single-node Slurm cluster (Debian's slurm-wlm and munge),
# through profiles/slurm; its tables must be byte-identical to a local --cores 2 run.
# Needs root (it installs packages and writes /etc/slurm). Called from .ci/run.
set -euo pipefail

repo=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d /tmp/nongauss-slurm.XXXXXX)
pids=()
started=$(date +%s)

cleanup() {
    status=$?
    for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
    if [ -f /run/munge/munged.pid ]; then kill "$(cat /run/munge/munged.pid)" 2>/dev/null || true; fi
    if [ "$status" -ne 0 ]; then
        echo "slurm e2e FAILED (status $status); daemon logs:" >&2
        tail -n 20 /var/log/slurm/slurmctld.log /var/log/slurm/slurmd.log 2>/dev/null >&2 || true
    fi
    exit "$status"
}
trap cleanup EXIT

echo "== installing slurm-wlm and munge"
export DEBIAN_FRONTEND=noninteractive
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
fi

echo "== starting munged"
mkdir -p /etc/munge /run/munge /var/lib/munge /var/log/munge
[ -s /etc/munge/munge.key ] || mungekey --create --keyfile /etc/munge/munge.key
chown -R munge:munge /etc/munge /run/munge /var/lib/munge /var/log/munge
chmod 0700 /etc/munge
chmod 0400 /etc/munge/munge.key
runuser -u munge -- /usr/sbin/munged --force

echo "== writing /etc/slurm/slurm.conf from slurmd -C"
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
node=$(slurmd -C | head -n 1 | sed -E 's/^NodeName=[^ ]+/NodeName=localhost NodeAddr=127.0.0.1/; s/ UpTime=.*//')
cat > /etc/slurm/slurm.conf <<CONF
ClusterName=nongauss
SlurmctldHost=localhost
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MinJobAge=300
ReturnToService=2
$node
PartitionName=main Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF

echo "== starting slurmctld and slurmd"
slurmctld -D >/dev/null 2>&1 &
pids+=($!)
slurmd -D -N localhost >/dev/null 2>&1 &
pids+=($!)
for _ in $(seq 60); do
    if sinfo -h -o "%t" 2>/dev/null | grep -qE "^(idle|mix)"; then break; fi
    sleep 1
done
sinfo

copy() {
    mkdir -p "$1"
    cp -rL "$repo/Snakefile" "$repo/config" "$repo/workflow" "$repo/profiles" "$1/"
}

echo "== the tiny study through profiles/slurm"
copy "$work/slurm"
(cd "$work/slurm" && timeout -s KILL 900 snakemake --profile profiles/slurm \
    --configfile config/tiny.yaml > snakemake.log 2>&1) || {
    tail -n 40 "$work/slurm/snakemake.log" >&2
    exit 1
}

echo "== the same study locally, --cores 2"
copy "$work/local"
(cd "$work/local" && timeout -s KILL 900 snakemake --cores 2 --configfile config/tiny.yaml \
    > snakemake.log 2>&1)

echo "== checks"
log="$work/slurm/snakemake.log"
submissions=$(grep -cE "submitted with SLURM jobid|SLURM jobid [0-9]+" "$log" || true)
local_jobs=$(grep -cE "^localrule " "$log" || true)
slurm_logs=$(find "$work/slurm/.snakemake/slurm_logs" -name "*.log" | wc -l)
jobs=$(find "$work/slurm/results/tiny/benchmarks" -name "*.tsv" | wc -l)
echo "Slurm submissions: $submissions; Slurm log files: $slurm_logs; jobs run: $jobs; local rules: $local_jobs"
[ "$submissions" -gt 0 ] || { echo "no job was submitted to Slurm" >&2; exit 1; }
[ "$slurm_logs" -eq "$submissions" ] || { echo "a submitted job left no Slurm log" >&2; exit 1; }
# Every job but the target rule `all` ran inside Slurm.
[ "$local_jobs" -le 1 ] || { echo "jobs ran outside Slurm: $(grep -E '^localrule ' "$log" | sort | uniq -c)" >&2; exit 1; }
for table in kurtosis.h5 products.h5; do
    cmp "$work/slurm/results/tiny/tables/$table" "$work/local/results/tiny/tables/$table"
done
echo "tables byte-identical to the local run"
echo "slurm e2e passed in $(( $(date +%s) - started )) s"
rm -rf "$work"
