#!/bin/sh
# The environment map's load and sampling-table build times (docs/rendering.md, environment
# lighting): for maps of 512 x 256, 2048 x 1024 and 4096 x 2048 texels from tripla_gen_env,
# the median of 5 renders' timing reports (--spp 1 on a 16-pixel Cornell box, so the map
# dominates), on one CPU and on two (taskset; TBB follows the affinity mask).
# usage: tools/gen_env/measure_tables.sh BUILD_DIR [WORK_DIR]
set -eu
build=$1
work=${2:-$build/env_tables}
mkdir -p "$work"
echo "| map | texels | table bytes | load ms | build ms, 1 CPU | build ms, 2 CPUs |"
echo "|---|---|---|---|---|---|"
for width in 512 2048 4096; do
    map=$work/sky$width.exr
    "$build/tools/gen_env/tripla_gen_env" -o "$map" --width $width -f 2>/dev/null
    for cpus in 0 0,1; do
        for run in 1 2 3 4 5; do
            taskset -c $cpus "$build/app/tripla" scenes/cornell-box.gltf --env "$map" --spp 1 --width 16 \
                -o "$work/x.exr" --report "$work/x.json" -f 2>/dev/null
            python3 -c "import json; e = json.load(open('$work/x.json'))['environment']; print(e['time_ms']['build'], e['time_ms']['load'], e['table_bytes'])"
        done | sort -n | sed -n 3p >"$work/median_$cpus"
    done
    read -r one load bytes <"$work/median_0"
    read -r two _ _ <"$work/median_0,1"
    printf "| %d x %d | %d | %d | %.0f | %.1f | %.1f |\n" $width $((width / 2)) $((width * width / 2)) "$bytes" "$load" "$one" "$two"
done
echo
echo "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) hardware threads," \
     "load average $(cut -d' ' -f1-3 /proc/loadavg), tripla $(git rev-parse --short HEAD)"
