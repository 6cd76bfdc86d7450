#!/usr/bin/env bash
# What splitting a frame costs and gains: renders SCENE whole and in 2 and 4 parts (bands
# of rows, and ranges of samples), one part after another, each on one thread, and
# prints a markdown table. A part's time is its process's CPU time, user + system (start,
# scene load, BVH build, render, EXR write): on one thread that is its wall time on an
# idle core, and unlike wall time it barely moves when other work shares the machine.
# The merge's is `tripla merge`'s. On a cluster where every part has a node to itself,
# the frame takes the slowest part plus the merge, and the parts together cost the sum.
# Each number is the median of RUNS runs after one untimed warm-up. Checks that each
# merge equals the whole render (idiff).
#
#   tools/slurm/measure_split.sh TRIPLA SCENE RUNS -- TRIPLA_OPTIONS...
# e.g. tools/slurm/measure_split.sh build/release/app/tripla scenes/cornell-box.gltf 5 -- \
#        --width 640 --height 640 --spp 16
set -euo pipefail
[ $# -ge 4 ] && [ "$4" = -- ] || { sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
tripla=$1 scene=$2 runs=$3
shift 4
opts=("$@")
width="" height="" spp=16
for ((i = 0; i < ${#opts[@]}; i++)); do
    case ${opts[i]} in --width) width=${opts[i + 1]} ;; --height) height=${opts[i + 1]} ;; --spp) spp=${opts[i + 1]} ;; esac
done
[ -n "$width" ] && [ -n "$height" ] || { echo "measure_split: give --width and --height" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# run_ms <args...>: runs tripla, prints its CPU time (user + system) in ms (10 ms steps).
run_ms() {
    /usr/bin/time -f "%U %S" -o "$work/time" "$tripla" "$@" --force 2>"$work/log" || { cat "$work/log" >&2; exit 1; }
    awk '{printf "%d\n", ($1 + $2) * 1000 + 0.5}' "$work/time"
}
median() { printf '%s\n' "$@" | sort -n | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

# part_opts <split> <k> <n>: the --crop or --sample-range of part k of n.
part_opts() {
    if [ "$1" = rows ]; then echo "--crop 0,$(($2 * height / $3)),$width,$((($2 + 1) * height / $3))"
    else echo "--sample-range $(($2 * spp / $3)),$((($2 + 1) * spp / $3 - $2 * spp / $3))"; fi
}

run_ms "$scene" -o "$work/whole.exr" "${opts[@]}" --threads 1 >/dev/null  # warm-up
whole=()
for ((r = 0; r < runs; r++)); do whole+=("$(run_ms "$scene" -o "$work/whole.exr" "${opts[@]}" --threads 1)"); done
t1=$(median "${whole[@]}")

echo "| parts | split | slowest part ms | merge ms | frame ms (slowest + merge) | speed-up | parts' sum ms | overhead |"
echo "|---|---|---|---|---|---|---|---|"
echo "| 1 | - | $t1 | - | $t1 | 1.00 | $t1 | 0 % |"
for n in 2 4; do
    for split in rows samples; do
        slowest=() sums=() merges=()
        for ((r = 0; r < runs; r++)); do
            max=0 sum=0 files=()
            for ((k = 0; k < n; k++)); do
                # shellcheck disable=SC2046
                t=$(run_ms "$scene" -o "$work/part$k.exr" "${opts[@]}" --threads 1 $(part_opts "$split" "$k" "$n"))
                sum=$((sum + t))
                [ "$t" -gt "$max" ] && max=$t
                files+=("$work/part$k.exr")
            done
            slowest+=("$max") sums+=("$sum")
            merges+=("$(run_ms merge "${files[@]}" -o "$work/merged.exr")")
            tolerance=0
            [ "$split" = samples ] && tolerance=1e-5  # float rounding (merge_parts.h)
            idiff -fail "$tolerance" -warn "$tolerance" "$work/whole.exr" "$work/merged.exr" >/dev/null ||
                { echo "measure_split: the $n-part $split merge differs from the whole render" >&2; exit 1; }
        done
        s=$(median "${slowest[@]}") m=$(median "${merges[@]}") total=$(median "${sums[@]}")
        awk -v n="$n" -v how="$split" -v s="$s" -v m="$m" -v total="$total" -v t1="$t1" 'BEGIN {
            printf "| %d | %s | %d | %d | %d | %.2f | %d | %+.1f %% |\n", n, how, s, m, s + m, t1 / (s + m), total,
                   100 * (total - t1) / t1 }'
    done
done
