#!/usr/bin/env bash
# `swarm experiment run --slurm` against a real single-node Slurm cluster that
# this test starts and stops (munged, slurmctld and slurmd of Debian's
# slurm-wlm and munge, configured in a scratch folder, on ports of their own).
# experiments/tiny.yaml goes through Slurm in one folder and through `--jobs 2`
# in another: every result file must be byte for byte the same (the report's
# README.md but for its wall-time column). A second submission while the first
# is queued is refused, and one after it finished submits nothing.
# Exits 77 (ctest: skipped, with the reason) when Slurm cannot start here.
# Usage: slurm_test.sh <swarm> <source-dir> <scratch-dir>
set -euo pipefail
swarm="$1" source="$2" scratch="$3/slurm_test"

skip() { echo "SKIPPED: $*"; exit 77; }
[[ $(id -u) -eq 0 ]] || skip "the daemons are started as root here (slurmd runs the jobs' processes)"
for tool in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$tool" >/dev/null || skip "$tool is not installed (Debian: slurm-wlm and munge; scripts/setup.sh installs them)"
done

rm -rf "$scratch"
mkdir -p "$scratch"/{etc,state,spool,log,munge,viaslurm,viajobs}
etc="$scratch/etc"
host=$(hostname -s)
pids=()
cleanup() {
  # Stopped by their own pids, in reverse order of starting.
  for ((i = ${#pids[@]} - 1; i >= 0; --i)); do kill "${pids[$i]}" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
}
trap cleanup EXIT

# munge: a key and socket of our own.
head -c 1024 /dev/urandom >"$scratch/munge/munge.key"
chmod 400 "$scratch/munge/munge.key"
munged --force --key-file="$scratch/munge/munge.key" --socket="$scratch/munge/munge.sock" \
  --pid-file="$scratch/munge/munged.pid" --log-file="$scratch/munge/munged.log" \
  --seed-file="$scratch/munge/munged.seed" || skip "munged would not start: $(tail -1 "$scratch/munge/munged.log" 2>/dev/null)"
for _ in $(seq 50); do [[ -s "$scratch/munge/munged.pid" ]] && break; sleep 0.1; done
pids+=("$(cat "$scratch/munge/munged.pid")")

cpus=$(nproc)
cat >"$etc/slurm.conf" <<EOF
ClusterName=swarmtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$scratch/munge/munge.sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/slurmctld.pid
SlurmdPidFile=$scratch/slurmd.pid
SlurmctldLogFile=$scratch/log/slurmctld.log
SlurmdLogFile=$scratch/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$etc/slurm.conf"
slurmctld -i || skip "slurmctld would not start: $(tail -3 "$scratch/log/slurmctld.log" 2>/dev/null)"
for _ in $(seq 50); do [[ -s "$scratch/slurmctld.pid" ]] && break; sleep 0.1; done
[[ -s "$scratch/slurmctld.pid" ]] || skip "slurmctld did not start: $(tail -3 "$scratch/log/slurmctld.log")"
pids+=("$(cat "$scratch/slurmctld.pid")")
slurmd || skip "slurmd would not start: $(tail -3 "$scratch/log/slurmd.log" 2>/dev/null)"
for _ in $(seq 50); do [[ -s "$scratch/slurmd.pid" ]] && break; sleep 0.1; done
[[ -s "$scratch/slurmd.pid" ]] || skip "slurmd did not start: $(tail -3 "$scratch/log/slurmd.log")"
pids+=("$(cat "$scratch/slurmd.pid")")
for _ in $(seq 100); do sinfo --noheader --format=%t 2>/dev/null | grep -q idle && break; sleep 0.2; done
sinfo --noheader --format=%t | grep -q idle || skip "the node did not come up: $(sinfo 2>&1 | tail -2)"
echo "slurm: one node ($host, $cpus CPUs) up"

manifest="$source/experiments/tiny.yaml"
for dir in viaslurm viajobs; do ln -s "$source/scenarios" "$scratch/$dir/scenarios"; done

cd "$scratch/viaslurm"
"$swarm" experiment run "$manifest" --slurm --partition=debug --cpus-per-task=1 | tee submit.txt
grep -q "5 jobs of 5 submitted to Slurm as 2 arrays" submit.txt
# While it is queued or running, a second submission is refused.
if "$swarm" experiment run "$manifest" --slurm 2>second.txt; then
  echo "FAILED: a second submission while the first is queued should be refused"; exit 1
fi
grep -q "queued or running on Slurm already" second.txt
# Wait for both arrays to leave the queue (the tiny trainings take seconds).
for _ in $(seq 600); do
  [[ -z "$(squeue --noheader --format=%A)" ]] && break
  sleep 0.5
done
[[ -z "$(squeue --noheader --format=%A)" ]] || { echo "FAILED: the jobs did not finish"; squeue; exit 1; }
cat runs/experiments/tiny/slurm/*.out >slurm_output.txt || true
"$swarm" experiment run "$manifest" --slurm | tee again.txt
grep -q "every job done (5)" again.txt || { echo "FAILED: a job did not finish under Slurm:"; cat slurm_output.txt; exit 1; }
"$swarm" experiment report "$manifest" >/dev/null

cd "$scratch/viajobs"
"$swarm" experiment run "$manifest" --jobs 2 --quiet >/dev/null
"$swarm" experiment report "$manifest" >/dev/null

# The same results either way: every file byte for byte, the README but for wall times.
cd "$scratch"
differ=0
while IFS= read -r file; do
  if [[ "$file" == */README.md ]]; then
    strip() { sed -E 's/[0-9]+(\.[0-9]+)? (s|min|h)\b/T/g; s/[0-9]+:[0-9]{2}:[0-9]{2}/T/g' "$1"; }
    cmp -s <(strip "viaslurm/$file") <(strip "viajobs/$file") || { echo "differs: $file"; differ=1; }
  else
    cmp -s "viaslurm/$file" "viajobs/$file" || { echo "differs: $file"; differ=1; }
  fi
done < <(cd viaslurm && find results -type f | sort)
[[ $(cd viaslurm && find results -type f | wc -l) -eq $(cd viajobs && find results -type f | wc -l) ]] || {
  echo "FAILED: the two reports hold different files"; differ=1; }
[[ $differ -eq 0 ]] || exit 1
echo "through Slurm and through --jobs 2: $(cd viaslurm && find results -type f | wc -l) result files, the same"
