#!/usr/bin/env bash
# Renders frames on a Slurm cluster: each frame is split into N parts (bands of rows, or
# ranges of sample indices), rendered by a job array with one task per part, then put back
# together by `tripla merge` in a job that depends on the array (afterok).
#
#   tools/slurm/submit_render.sh --dir SHARED_DIR --parts N [options] SCENE... -- TRIPLA_OPTIONS...
#
# Options:
#   --dir DIR          shared directory (every node sees it): parts, frames, logs, settings
#   --parts N          parts per frame (default 4)
#   --split rows|samples  split into bands of rows (default) or ranges of samples
#   --tripla PATH      the tripla binary as the nodes see it (default: tripla on PATH)
#   --cpus N           CPUs per task, passed to tripla as --threads (default 1)
#   --max-running N    at most N tasks of the array at once (sbatch --array=...%N)
#   --sbatch ARGS      more sbatch options for both jobs, one string (e.g. "--partition=render")
# SCENE...: one glTF per frame (a frame range is the list of its frames' files).
# TRIPLA_OPTIONS: the render's options, the same for every part. --split rows needs
# --width and --height; --split samples divides --spp (tripla's default 16 when not given).
#
# Layout of DIR: job.env (the settings), parts/<frame>/rows-<y0>-<y1>.exr or
# samples-<first>-<count>.exr (with a .json report beside), frames/<frame>.exr and .json
# (the merged image and report), logs/.
#
# Idempotent: a part's file name says which part it is and is written atomically (a
# temporary file, then a link that never replaces), so a task whose part exists skips, and
# two tasks racing on one part leave one complete file. Running this script again with the
# same arguments submits only the parts that are missing (after a failed task, or to add
# frames never rendered) and a new merge, and cancels a merge still waiting on a failed
# array. One failed task can also be resubmitted by hand:
#   sbatch --array=<task> tools/slurm/render_task.sh DIR
#   sbatch --dependency=afterok:<that job> tools/slurm/merge_task.sh DIR
# (without --array, merge_task.sh merges every frame still missing).
# Prints "render job <id>" (when parts are missing) and "merge job <id>".
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# The naming rules (frame_stem, part_path) the tasks use: the duplicate check below must
# name frames exactly as they will be written.
source "$here/part_name.sh"

usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed -e '/^set -euo/d' -e 's/^# \{0,1\}//' >&2; exit 2; }
die() { echo "submit_render: $*" >&2; exit 2; }

dir="" parts=4 split=rows tripla=tripla cpus=1 max_running="" sbatch_extra=""
scenes=()
while [ $# -gt 0 ]; do
    # --option=value is the same as --option value.
    case $1 in
        --dir=*|--parts=*|--split=*|--tripla=*|--cpus=*|--max-running=*|--sbatch=*)
            set -- "${1%%=*}" "${1#*=}" "${@:2}" ;;
        --dir|--parts|--split|--tripla|--cpus|--max-running|--sbatch)
            [ $# -ge 2 ] || die "$1 needs a value" ;;
    esac
    case $1 in
        --dir) dir=$2; shift 2 ;;
        --parts) parts=$2; shift 2 ;;
        --split) split=$2; shift 2 ;;
        --tripla) tripla=$2; shift 2 ;;
        --cpus) cpus=$2; shift 2 ;;
        --max-running) max_running=$2; shift 2 ;;
        --sbatch) sbatch_extra=$2; shift 2 ;;
        -h|--help) usage ;;
        --) shift; break ;;
        -*) die "unknown option $1 (see --help)" ;;
        *) scenes+=("$1"); shift ;;
    esac
done
opts=("$@")
[ -n "$dir" ] || die "--dir is required"
[ ${#scenes[@]} -gt 0 ] || die "no scene given"
[[ $parts =~ ^[1-9][0-9]*$ ]] || die "--parts $parts: want a positive integer"
[[ $cpus =~ ^[1-9][0-9]*$ ]] || die "--cpus $cpus: want a positive integer"
[ "$split" = rows ] || [ "$split" = samples ] || die "--split $split: want rows or samples"
[ -z "$max_running" ] || [[ $max_running =~ ^[1-9][0-9]*$ ]] || die "--max-running $max_running: want a positive integer"
command -v sbatch >/dev/null || die "sbatch not found: is this a Slurm submit host?"

# The split needs the image size or the sample count; take them from the tripla options,
# in each form tripla's parser (CLI11) takes: --name VALUE and --name=VALUE, and for the
# short options -o FILE, -oFILE and -f alone or in a cluster (-fo FILE).
width="" height="" spp=16
for ((i = 0; i < ${#opts[@]}; i++)); do
    word=${opts[i]} value=""
    case $word in
        --*=*) name=${word%%=*} value=${word#*=} ;;
        --info|--force|--help|--version) name=$word ;;  # tripla's flags: no value follows
        --*) name=$word value=${opts[i + 1]:-}; i=$((i + 1)) ;;  # the next word is the value
        *) name=$word ;;
    esac
    case $name in
        --width) width=$value ;;
        --height) height=$value ;;
        --spp) spp=$value ;;
        --output|--crop|--sample-range|--threads|--report|--preview|--time-limit|--force)
            die "$word: set by the script for each part" ;;
        --*) ;;
        -*[of]*) die "$word: -o and -f are set by the script for each part" ;;
    esac
done
for v in width height spp; do
    [ -z "${!v}" ] || [[ ${!v} =~ ^[1-9][0-9]*$ ]] || die "--$v ${!v}: want a positive integer"
done
if [ "$split" = rows ]; then
    [ -n "$height" ] && [ -n "$width" ] || die "--split rows needs --width and --height among the tripla options"
    [ "$parts" -le "$height" ] || die "--parts $parts: more bands than the $height rows"
else
    [ "$parts" -le "$spp" ] || die "--parts $parts: more sample ranges than the $spp samples"
fi

tripla=$(command -v "$tripla") || die "tripla binary not found"
tripla=$(realpath "$tripla")
mkdir -p "$dir"
dir=$(realpath "$dir")
abs_scenes=()
stems=()
for s in "${scenes[@]}"; do
    [ -f "$s" ] || die "$s: no such scene file"
    abs_scenes+=("$(realpath "$s")")
    stem=$(frame_stem "$s")
    [ -n "$stem" ] || die "$s: a frame is named after its file without the extension, and this one has none left"
    for other in "${stems[@]}"; do [ "$other" != "$stem" ] || die "two frames are named $stem: the frames' outputs would collide"; done
    stems+=("$stem")
done

# The settings, as bash the tasks source. A directory holds one render: other settings refuse.
settings=$(
    printf 'TRIPLA=%q\nPARTS=%q\nSPLIT=%q\nCPUS=%q\nWIDTH=%q\nHEIGHT=%q\nSPP=%q\n' \
        "$tripla" "$parts" "$split" "$cpus" "$width" "$height" "$spp"
    printf 'SCENES=('; printf ' %q' "${abs_scenes[@]}"; printf ' )\n'
    printf 'OPTS=('; [ ${#opts[@]} -eq 0 ] || printf ' %q' "${opts[@]}"; printf ' )\n'
)
if [ -e "$dir/job.env" ]; then
    [ "$(cat "$dir/job.env")" = "$settings" ] ||
        die "$dir holds a render with other settings (see $dir/job.env): use another --dir"
else
    printf '%s\n' "$settings" >"$dir/job.env.tmp.$$" && mv "$dir/job.env.tmp.$$" "$dir/job.env"
fi
mkdir -p "$dir/parts" "$dir/frames" "$dir/logs"
# The tasks run from Slurm's copy of their script: they find the naming rules in DIR.
cp "$here/part_name.sh" "$dir/part_name.sh.tmp.$$" && mv "$dir/part_name.sh.tmp.$$" "$dir/part_name.sh"

# The parts still missing: their task indices (frame * parts + part).
source "$dir/job.env"
source "$dir/part_name.sh"
missing=()
frames_left=0
for ((f = 0; f < ${#abs_scenes[@]}; f++)); do
    [ -e "$dir/frames/${stems[f]}.exr" ] && continue
    frames_left=$((frames_left + 1))
    for ((k = 0; k < parts; k++)); do
        [ -e "$(part_path "$dir" "${abs_scenes[f]}" "$k")" ] || missing+=($((f * parts + k)))
    done
done
if [ "$frames_left" -eq 0 ]; then
    echo "every frame is in $dir/frames: nothing to submit"
    exit 0
fi

# A merge still waiting from an earlier submission waits on a failed array: replace it.
if [ -s "$dir/merge.jobid" ]; then
    old=$(cat "$dir/merge.jobid")
    if squeue -h -j "$old" -o %T 2>/dev/null | grep -q PENDING; then
        scancel "$old" && echo "cancelled the earlier merge job $old"
    fi
fi

read -r -a extra <<<"$sbatch_extra"
dependency=()
if [ ${#missing[@]} -gt 0 ]; then
    array=$(IFS=,; echo "${missing[*]}")
    [ -z "$max_running" ] || array="$array%$max_running"
    render_job=$(sbatch --parsable "${extra[@]}" --job-name=tripla-render --array="$array" \
        --cpus-per-task="$cpus" --output="$dir/logs/render-%A_%a.out" \
        "$here/render_task.sh" "$dir")
    render_job=${render_job%%;*}
    echo "render job $render_job: ${#missing[@]} of $((${#abs_scenes[@]} * parts)) parts"
    dependency=(--dependency=afterok:"$render_job")
fi
merge_job=$(sbatch --parsable "${extra[@]}" "${dependency[@]}" --job-name=tripla-merge \
    --array=0-$((${#abs_scenes[@]} - 1)) --cpus-per-task=1 --output="$dir/logs/merge-%A_%a.out" \
    "$here/merge_task.sh" "$dir")
merge_job=${merge_job%%;*}
echo "$merge_job" >"$dir/merge.jobid"
echo "merge job $merge_job"
