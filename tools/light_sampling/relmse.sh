#!/bin/bash
# Per-sample noise: relMSE of 64-spp renders (seeds 10..13, 2 threads) against a 4096-spp
# reference (seed 1), with the reference's own share removed (x 1 / (1 + spp / 4096)).
# Usage: relmse.sh TRIPLA IMAGE_DIFF REF_TRIPLA DIR TAG SCENE WIDTH HEIGHT
# The reference ref_<scene>.exr in DIR is rendered by REF_TRIPLA once and reused.
# Extra environment (TRIPLA_MEASURE_* in a measurement build) reaches the test renders only.
# Prints: TAG SCENE mean-relMSE and the four values.
set -u
T=$1; D=$2; R=$3; O=$4; TAG=$5; S=$6; W=$7; H=$8
SPP=64
cd "$O"
n=$(basename "${S%.*}")
[ -f "ref_$n.exr" ] || env -u TRIPLA_MEASURE_SPHERICAL_MIN -u TRIPLA_MEASURE_DIST_RATIO -u TRIPLA_MEASURE_WARP_RATIO \
    "$R" "$S" --spp 4096 --width "$W" --height "$H" --threads 2 --seed 1 -o "ref_$n.exr" > "ref_$n.log" 2>&1
vals=""
for seed in 10 11 12 13; do
    "$T" "$S" --spp $SPP --width "$W" --height "$H" --threads 2 --seed $seed -o "t_$TAG.exr" --force > /dev/null 2>&1
    vals="$vals $("$D" "t_$TAG.exr" "ref_$n.exr" | awk '/^rel_mse/ {print $2}')"
done
rm -f "t_$TAG.exr"
python3 -c "
v=[float(x)/(1+$SPP/4096) for x in '$vals'.split()]
print('$TAG $n relMSE %.4e  (%s)' % (sum(v)/len(v), ' '.join('%.4e' % x for x in v)))"
