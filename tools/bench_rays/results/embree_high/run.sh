#!/bin/bash
# wide8 planes against Embree at its high build quality (spatial splits), release binary,
# 1 thread, interleaved rounds. Rays from the bench's own generator.
set -e
cd "$(dirname "$0")/../../../.."
cmake --preset release >/dev/null && cmake --build build/release --target tripla_bench_rays
B=build/release/tools/bench_rays/tripla_bench_rays
for m in elephant armadillo 2CylinderEngine; do
  [ -d /tmp/tripla_rays/$m ] || $B --scene scenes/fetched/$m.glb --gen-rays /tmp/tripla_rays/$m --gen-only
  $B --scene scenes/fetched/$m.glb --rays /tmp/tripla_rays/$m --bvh wide8 --isect planes,projection --threads 1 \
     --runs 5 --min-agreement 0.999 --embree-quality high --json tools/bench_rays/results/embree_high/${m}.json
done
