#!/bin/bash
# An antnav batch as a Slurm job array: copy this file, edit the four settings below, then
#   sbatch antnav-array.sbatch
# and, once the array has finished,
#   antnav merge results/part-*.jsonl --out results/all.jsonl --summary results/summary.json
# Each array task runs its own slice of the runs (`--shard auto` reads the task's index and
# the array's size from Slurm) into its own part file. A task that is requeued (node
# failure) or run again (`sbatch --array=K`) resumes its part: the runs already in it are
# skipped, and a line cut off by a kill is dropped first. With --shards the task id is the
# shard's number, so a task submitted again alone (sbatch --array=K) keeps its slice.
#
#SBATCH --job-name=antnav
#SBATCH --array=1-4
#SBATCH --cpus-per-task=2
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=antnav-%A_%a.log

set -euo pipefail

# --- edit these (or pass them with sbatch --export=ALL,INPUTS=...,SEEDS=...) -------------
ANTNAV=${ANTNAV:-antnav}                                    # the binary
INPUTS=${INPUTS:-"worlds/*.toml worlds/scenarios/*.toml"}   # worlds and scenarios (globs)
SEEDS=${SEEDS:-1..100}                                      # N (1..N) or A..B, both ends included
OUT=${OUT:-results}                                         # the parts' directory
SHARDS=${SHARDS:-4}                                         # = the N of --array=1-N above
# Further batch flags (--jitter, --sweep, a --config file, ...) go in EXTRA.
EXTRA=${EXTRA:-}
# ----------------------------------------------------------------------------------------

mkdir -p "$OUT"
# shellcheck disable=SC2086  # INPUTS and EXTRA are word lists on purpose
exec "$ANTNAV" batch $INPUTS --seeds "$SEEDS" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
    --shard auto --shards "$SHARDS" --out "$OUT/part-${SLURM_ARRAY_TASK_ID}.jsonl" $EXTRA
