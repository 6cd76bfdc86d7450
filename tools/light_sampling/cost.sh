#!/bin/bash
# Deterministic cost of a render: instructions executed in the path integrator (callgrind's
# inclusive Ir of PathIntegrator::radiance, which includes light sampling, tracing and
# shading; scene load, BVH build, TBB's scheduling and image output are left out), 1 thread.
# Usage: cost.sh TRIPLA SCENE WIDTH HEIGHT SPP     (prints the count)
# Extra environment (e.g. TRIPLA_MEASURE_* in a measurement build) is passed through.
set -u
T=$1; S=$2; W=$3; H=$4; SPP=$5
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.out" "$T" "$S" --spp "$SPP" --width "$W" --height "$H" \
    --threads 1 -o "$tmp/out.exr" > "$tmp/log" 2>&1 || { cat "$tmp/log" >&2; exit 1; }
callgrind_annotate --inclusive=yes "$tmp/cg.out" 2>/dev/null |
    awk '/PathIntegrator<.*>::radiance</ { gsub(",", "", $1); s += $1 } END { print s }'
