#!/bin/bash
# The release table (docs/performance.md): wide8 planes against Embree's default (medium) and
# high build quality, release binary (the one users install), 1 thread, interleaved rounds, on
# the fetched meshes and on a 5.4 M-triangle scene made of them (make_big_scene.py). Rays from
# the bench's own generator. Brute-force validation on 256 rays per set (4096 takes hours on
# 5 M triangles); every ray is still checked against the binary BVH and against Embree.
set -e
cd "$(dirname "$0")/../../../.."
cmake --preset release >/dev/null && cmake --build build/release --target tripla_bench_rays
B=build/release/tools/bench_rays/tripla_bench_rays
out=tools/bench_rays/results/release_wide8
big=/tmp/tripla_big5m.glb
[ -f $big ] || python3 tools/bench_rays/make_big_scene.py $big scenes/fetched/stanford-dragon.glb \
    scenes/fetched/elephant.glb scenes/fetched/armadillo.glb scenes/fetched/2CylinderEngine.glb
for m in bunny elephant armadillo 2CylinderEngine stanford-dragon big5m; do
  scene=scenes/fetched/$m.glb
  [ $m = big5m ] && scene=$big
  [ -d /tmp/tripla_rays/$m ] || $B --scene $scene --gen-rays /tmp/tripla_rays/$m --gen-only --validate 16 >/dev/null
  for q in medium high; do
    $B --scene $scene --rays /tmp/tripla_rays/$m --bvh wide8 --isect planes --threads 1 --runs 5 \
       --validate 256 --min-agreement 0.999 --embree-quality $q --json $out/${m}_$q.json > $out/${m}_$q.log
  done
done
python3 $out/table.py $out/*_medium.json
