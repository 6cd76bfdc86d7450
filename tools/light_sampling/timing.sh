#!/bin/bash
# Render time of variants at equal spp, alternating runs (ROUNDS rounds, every variant once
# per round, so the shared machine's load hits all alike), 2 threads, 64 spp.
# Usage: timing.sh ROUNDS DIR "TAG:TRIPLA:ENV=V,ENV=V" ...   Prints each variant's times
# and its median over the first variant's median.
set -u
ROUNDS=$1; O=$2; shift 2
cd "$O"
for sc in cornell.gltf:128:128 arma-near.glb:160:120; do
    IFS=: read -r f w h <<< "$sc"
    declare -A ms=()
    for ((r = 0; r < ROUNDS; ++r)); do
        for v in "$@"; do
            IFS=: read -r tag bin envs <<< "$v"
            t=$(env ${envs//,/ } "$bin" "$f" --spp 64 --width "$w" --height "$h" --threads 2 -o timing.exr --force 2>&1 |
                grep -o 'render [0-9]* ms' | grep -o '[0-9]*')
            ms[$tag]="${ms[$tag]:-} $t"
        done
    done
    first=""
    for v in "$@"; do
        tag=${v%%:*}; [ -z "$first" ] && first=$tag
        python3 -c "
import statistics as s
t=[int(x) for x in '${ms[$tag]}'.split()]; b=[int(x) for x in '${ms[$first]}'.split()]
print('%-10s %-8s median %5d ms %s  / %s: %.3f' % ('$f', '$tag', s.median(t), t, '$first', s.median(t)/s.median(b)))"
    done
    unset ms
done
rm -f timing.exr
