#!/usr/bin/env bash
# The Slurm recipe end to end (issue #18), on a single-node Slurm of its own: installs
# slurm-wlm and munge if missing, starts munged, slurmctld and slurmd on this host with a
# configuration, ports, sockets and state in a temporary directory (a Slurm the machine
# already runs is not touched), submits deploy/slurm/antnav-array.sbatch as an array of 4
# tasks over the shipped worlds and scenarios, cancels one task mid-run and runs it again,
# merges the parts, checks them against a local `antnav batch` of the same runs, and stops
# the daemons it started by their PIDs, whatever happened.
#
#   bash .ci/slurm-test.sh [ANTNAV_BINARY]     (default: target/debug/antnav, built if missing)
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
start_s=$(date +%s)
say() { echo "slurm-test [$(( $(date +%s) - start_s )) s]: $*"; }

bin=${1:-$repo/target/debug/antnav}
if [ ! -x "$bin" ]; then
    cargo build --quiet
fi

if ! command -v slurmctld > /dev/null || ! command -v munged > /dev/null; then
    say "installing slurm-wlm and munge"
    sudo_=""
    if [ "$(id -u)" != 0 ]; then sudo_="sudo"; fi
    $sudo_ apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo_ apt-get install -y -qq slurm-wlm munge > /dev/null
fi

t=$(mktemp -d /tmp/antnav-slurm.XXXXXX)
chmod 755 "$t"
pids=()
cleanup() {
    code=$?
    for f in "$t/slurmd.pid" "$t/slurmctld.pid" "$t/munged.pid"; do
        if [ -s "$f" ]; then
            pid=$(cat "$f")
            kill "$pid" 2> /dev/null || true
            for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
            kill -9 "$pid" 2> /dev/null || true
        fi
    done
    if [ "$code" != 0 ]; then
        echo "slurm-test: FAILED (exit $code); daemon logs:" >&2
        tail -n 20 "$t"/*.log >&2 2> /dev/null || true
    fi
    rm -rf "$t"
    exit "$code"
}
trap cleanup EXIT

# munge: a key and a socket of our own.
mkdir -p "$t/munge"
chmod 700 "$t/munge"
mungekey --create --keyfile="$t/munge/munge.key" --force > /dev/null 2>&1 \
    || dd if=/dev/urandom of="$t/munge/munge.key" bs=1024 count=1 2> /dev/null
chmod 600 "$t/munge/munge.key"
munged --force --key-file="$t/munge/munge.key" --socket="$t/munge/munge.sock" \
    --pid-file="$t/munged.pid" --log-file="$t/munged.log" --seed-file="$t/munge/seed"

host=$(hostname -s)
node=$(slurmd -C | head -n 1 | sed -e 's/ UpTime.*//' -e "s/^NodeName=[^ ]*/NodeName=$host/")
mkdir -p "$t/state" "$t/spool"
cat > "$t/slurm.conf" <<CONF
ClusterName=antnavci
SlurmctldHost=$host
SlurmUser=$(id -un)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$t/munge/munge.sock
SlurmctldPort=16917
SlurmdPort=16918
StateSaveLocation=$t/state
SlurmdSpoolDir=$t/spool
SlurmctldPidFile=$t/slurmctld.pid
SlurmdPidFile=$t/slurmd.pid
SlurmctldLogFile=$t/slurmctld.log
SlurmdLogFile=$t/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
$node State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$t/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
say "daemons started; waiting for the node"
for i in $(seq 60); do
    state=$(sinfo -h -o '%T' 2> /dev/null | head -n 1 || true)
    if [ "$state" = "idle" ]; then break; fi
    if [ "$i" = 60 ]; then
        echo "slurm-test: the node did not become idle in 60 s (sinfo says '${state:-nothing}')" >&2
        exit 1
    fi
    sleep 1
done
say "node idle"

inputs="worlds/*.toml worlds/scenarios/*.toml"
seeds=1..15
out="$t/out"
export_vars="ALL,ANTNAV=$bin,INPUTS=$inputs,SEEDS=$seeds,OUT=$out,SHARDS=4"
submit() {
    sbatch --parsable --chdir="$repo" --cpus-per-task=1 --output="$t/task-%a.log" \
        --export="$export_vars" "$@" deploy/slurm/antnav-array.sbatch
}
job=$(submit --array=1-4)
say "submitted array job $job"

# Cancel task 2 once it has written a few runs, then run it again.
part2="$out/part-2.jsonl"
for i in $(seq 600); do
    if [ -s "$part2" ] && [ "$(wc -l < "$part2")" -ge 3 ]; then break; fi
    if [ "$i" = 600 ]; then echo "slurm-test: task 2 never started writing" >&2; exit 1; fi
    sleep 0.2
done
scancel "${job}_2"
say "cancelled task ${job}_2 after $(wc -l < "$part2") runs"
for i in $(seq 100); do
    if ! squeue -h -j "${job}_2" 2> /dev/null | grep -q .; then break; fi
    sleep 0.2
done
cancelled_lines=$(wc -l < "$part2")
again=$(submit --array=2)
say "resubmitted task 2 as job $again"

# Wait for both jobs, at most 4 minutes.
for i in $(seq 240); do
    if ! squeue -h -j "$job,$again" 2> /dev/null | grep -q .; then break; fi
    if [ "$i" = 240 ]; then echo "slurm-test: the jobs did not finish in 4 minutes" >&2; squeue >&2; exit 1; fi
    sleep 1
done
say "array finished"
if ! grep -q "shard 2/4" "$t/task-2.log" || ! grep -q "already in" "$t/task-2.log"; then
    echo "slurm-test: the rerun of task 2 did not resume its part:" >&2
    cat "$t/task-2.log" >&2
    exit 1
fi
say "task 2 resumed: $(grep 'already in' "$t/task-2.log" | tail -n 1)"

"$bin" merge "$out"/part-*.jsonl --out "$t/merged.jsonl" > /dev/null
# shellcheck disable=SC2086
"$bin" batch $inputs --seeds "$seeds" --jobs 2 --out "$t/local.jsonl" > /dev/null 2>&1
python3 - "$t/merged.jsonl" "$t/local.jsonl" "$cancelled_lines" <<'PY'
import json, sys
def load(p):
    rows = []
    for line in open(p):
        r = json.loads(line)
        for k in [k for k in r if k.endswith("_ms")]:
            del r[k]
        rows.append(json.dumps(r, sort_keys=True))
    return sorted(rows)
merged, local = load(sys.argv[1]), load(sys.argv[2])
if len(merged) < 200:
    sys.exit(f"slurm-test: only {len(merged)} runs merged")
if merged != local:
    diff = sorted(set(merged) ^ set(local))[:3]
    sys.exit(f"slurm-test: merged records differ from a local batch ({len(merged)} vs {len(local)}): {diff}")
print(f"slurm-test: {len(merged)} runs merged, equal to a local batch of the same runs "
      f"(task 2 cancelled after {sys.argv[3]} runs and resumed)")
PY
say "passed"
