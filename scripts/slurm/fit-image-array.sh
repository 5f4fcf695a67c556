#!/usr/bin/env bash
# A Slurm job array for `elastocap fit-image` over a folder of frames: task
# K of N fits the K-th of N contiguous blocks of the frames (`--shard K/N`)
# into OUT/part-K.jsonl; `merge` joins the parts in frame order into
# OUT/fits.json (the output of one unsharded `--json` run).
#
#   sbatch --array=0-15 --export=ALL,FRAMES=run7,NEEDLE_MM=0.7176,DENSITY=998 \
#       scripts/slurm/fit-image-array.sh
#   sbatch --dependency=afterok:JOBID scripts/slurm/fit-image-array.sh merge
#
# Settings by environment: ELASTOCAP (default `elastocap` on PATH), FRAMES
# (a folder; its *.png, *.jpg, *.tif, *.bmp in name order), NEEDLE_MM or
# PX_PER_MM (the scale), DENSITY (kg/m^3), OUT (default fit-array).
#SBATCH --job-name=elastocap-fit-image
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

bin="${ELASTOCAP:-elastocap}"
out="${OUT:-fit-array}"

if [ "${1:-}" = "merge" ]; then
  parts=("$out"/part-*.jsonl)
  exec "$bin" fit-image --merge "${parts[@]}" --json > "$out/fits.json"
fi

: "${FRAMES:?set FRAMES to the folder of the frames}"
: "${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=0-N), or set SLURM_ARRAY_TASK_ID}"
count="${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))}"
k=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0} + 1))
shopt -s nullglob nocaseglob
frames=("$FRAMES"/*.png "$FRAMES"/*.jpg "$FRAMES"/*.jpeg "$FRAMES"/*.tif "$FRAMES"/*.tiff "$FRAMES"/*.bmp)
shopt -u nocaseglob
[ "${#frames[@]}" -gt 0 ] || { echo "no frames in $FRAMES" >&2; exit 2; }
IFS=$'\n' frames=($(printf '%s\n' "${frames[@]}" | sort)); unset IFS
scale=()
if [ -n "${NEEDLE_MM:-}" ]; then scale=(--needle-diameter-mm "$NEEDLE_MM"); fi
if [ -n "${PX_PER_MM:-}" ]; then scale=(--px-per-mm "$PX_PER_MM"); fi
mkdir -p "$out"
code=0
"$bin" fit-image "${frames[@]}" "${scale[@]}" --density "${DENSITY:?set DENSITY (kg/m^3)}" \
  --shard "$k/$count" --jsonl > "$out/part-$k.jsonl" || code=$?
# exit 1: a frame that did not fit is a result in its row, not a failed task
[ "$code" -le 1 ] || exit "$code"
