#!/usr/bin/env bash
# One task of the render array (submit_render.sh): renders part (task % PARTS) of frame
# (task / PARTS) into DIR/parts/<frame>/, unless that part exists already (it was written
# atomically, so it is complete). Usage: sbatch --array=... render_task.sh DIR
#SBATCH --job-name=tripla-render
set -euo pipefail
dir=$1
source "$dir/job.env"
source "$dir/part_name.sh"
task=${SLURM_ARRAY_TASK_ID:?render_task.sh runs as a task of a job array}
frame=$((task / PARTS))
[ "$frame" -lt ${#SCENES[@]} ] || { echo "task $task: no frame $frame (${#SCENES[@]} frames)" >&2; exit 1; }
scene=${SCENES[frame]}
part_args $((task % PARTS))  # in this shell: PART_ARGS is needed below
out=$dir/parts/$(frame_stem "$scene")/$PART_NAME.exr
if [ -e "$out" ]; then
    echo "task $task: $out exists, skipping"
    exit 0
fi
mkdir -p "$(dirname "$out")"
# A report without its image is left from a task that died after writing it: stale.
rm -f "${out%.exr}.json"
echo "task $task on $(hostname): $scene ${PART_ARGS[*]} -> $out"
if ! "$TRIPLA" "$scene" "${OPTS[@]}" "${PART_ARGS[@]}" --threads "${SLURM_CPUS_PER_TASK:-$CPUS}" \
    -o "$out" --report "${out%.exr}.json"; then
    # Another task rendering the same part (a resubmission racing the original) wrote it
    # first: tripla's no-replace write refused, and the part is there, complete.
    [ -e "$out" ] && { echo "task $task: $out was written by another task"; exit 0; }
    exit 1
fi
