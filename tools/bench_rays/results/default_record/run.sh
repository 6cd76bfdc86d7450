#!/bin/bash
# planes vs planes-local in the release bench: wide8, 1 thread, interleaved rounds.
set -e
cd "$(dirname "$0")/../../../.."
cmake --preset release >/dev/null && cmake --build build/release --target tripla_bench_rays
B=build/release/tools/bench_rays/tripla_bench_rays
for m in elephant armadillo 2CylinderEngine; do
  [ -d /tmp/tripla_rays/$m ] || $B --scene scenes/fetched/$m.glb --gen-rays /tmp/tripla_rays/$m --gen-only
  for i in 1 2 3; do
    $B --scene scenes/fetched/$m.glb --rays /tmp/tripla_rays/$m --bvh wide8 --isect planes,planes-local,projection --threads 1 --runs 5 --json tools/bench_rays/results/default_record/${m}_$i.json
  done
done
echo done
