#!/usr/bin/env bash
# One task of the merge array (submit_render.sh): merges the parts of frame (task) into
# DIR/frames/<frame>.exr with its timing report, unless that frame exists already.
# Usage: sbatch [--dependency=afterok:<render job>] merge_task.sh DIR
#SBATCH --job-name=tripla-merge
set -euo pipefail
dir=$1
source "$dir/job.env"
source "$dir/part_name.sh"
# Without --array (a merge resubmitted by hand), one task merges every frame.
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then frames=("$SLURM_ARRAY_TASK_ID"); else frames=($(seq 0 $((${#SCENES[@]} - 1)))); fi
status=0
for frame in "${frames[@]}"; do
    scene=${SCENES[frame]}
    out=$dir/frames/$(frame_stem "$scene").exr
    if [ -e "$out" ]; then
        echo "frame $frame: $out exists, skipping"
        continue
    fi
    files=()
    for ((k = 0; k < PARTS; k++)); do files+=("$(part_path "$dir" "$scene" "$k")"); done
    # tripla merge refuses missing parts itself; this names the file first.
    for f in "${files[@]}"; do [ -e "$f" ] || { echo "frame $frame: missing part $f" >&2; status=1; continue 2; }; done
    "$TRIPLA" merge "${files[@]}" -o "$out" --report "${out%.exr}.json" || status=1
done
exit $status
