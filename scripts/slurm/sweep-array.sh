#!/usr/bin/env bash
# A Slurm job array for a large `elastocap sweep` grid: task K of N runs
# every N-th line of the grid (`--shard K/N`, each line its own
# warm-started path), writing OUT/part-K; the merge (below, or the
# dependent job of docs/cluster.md) joins the parts into OUT/merged, the
# sweep the unsharded run writes.
#
#   sbatch --array=0-31 scripts/slurm/sweep-array.sh
#
# A task run again (`scontrol requeue`, or `sbatch --requeue` after a
# preemption) resumes its part from the lines already written
# (`sweep --resume`), so a time limit costs at most the lines in flight.
#   sbatch --dependency=afterok:JOBID scripts/slurm/sweep-array.sh merge
#
# Settings by environment (sbatch --export): ELASTOCAP (the binary, default
# `elastocap` on PATH), SCENE (a scene file; the built-in scene without
# it), VARY1 and VARY2 (the path's and the lines' FIELD=START:END:COUNT),
# OUT (default sweep-array), ELEMENTS (default 400), THREADS (default
# SLURM_CPUS_PER_TASK or 1).
#SBATCH --job-name=elastocap-sweep
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

bin="${ELASTOCAP:-elastocap}"
out="${OUT:-sweep-array}"
vary1="${VARY1:-drop.volume=0.01:0.1:1000}"
vary2="${VARY2:-membrane.pretension=1.5:10:1000}"
elements="${ELEMENTS:-400}"
threads="${THREADS:-${SLURM_CPUS_PER_TASK:-1}}"
scene=()
if [ -n "${SCENE:-}" ]; then scene=("$SCENE"); fi

if [ "${1:-}" = "merge" ]; then
  parts=("$out"/part-*)
  exec "$bin" sweep --merge "${parts[@]}" --out "$out/merged"
fi

: "${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=0-N), or set SLURM_ARRAY_TASK_ID}"
# the array's size: SLURM_ARRAY_TASK_COUNT (Slurm >= 20.02), else max - min + 1
count="${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))}"
k=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0} + 1))
mkdir -p "$out"
# a sweep ends with exit 1 when a point has no equilibrium: a result, not a failure
code=0
if [ -f "$out/part-$k/sweep.partial.json" ]; then
  # a requeued task (preempted, or past its time limit): go on from the lines written
  "$bin" sweep --resume "$out/part-$k" --threads "$threads" || code=$?
else
  "$bin" sweep "${scene[@]}" --vary "$vary1" --vary "$vary2" --elements "$elements" \
    --threads "$threads" --shard "$k/$count" --out "$out/part-$k" || code=$?
fi
[ "$code" -le 1 ] || exit "$code"
