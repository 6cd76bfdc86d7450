#!/bin/bash
# Spatial splits (SahBuildOptions::spatial_splits, `--bvh-quality high` in tripla): wide8 planes
# with budget 0 (off) and 0.3 against Embree's default (medium) and high build quality, release
# binary, 1 thread, interleaved rounds. Off and on alternate, each twice, so the guest's drift
# between invocations shows; the ratios to Embree are within one invocation. Rays from the
# bench's own generator (/tmp/tripla_rays/<mesh>, made as in ../release_wide8/run.sh).
set -e
cd "$(dirname "$0")/../../../.."
cmake --preset release >/dev/null && cmake --build build/release --target tripla_bench_rays
B=build/release/tools/bench_rays/tripla_bench_rays
out=tools/bench_rays/results/spatial_splits
big=/tmp/tripla_big5m.glb
for m in ${MESHES:-2CylinderEngine elephant armadillo stanford-dragon big5m}; do
  scene=scenes/fetched/$m.glb
  reps="1 2"
  if [ $m = big5m ]; then
    # The 5.4 M-triangle scene of ../release_wide8/run.sh, once (each invocation takes minutes).
    scene=$big
    reps=1
    [ -f $big ] || python3 tools/bench_rays/make_big_scene.py $big scenes/fetched/stanford-dragon.glb \
        scenes/fetched/elephant.glb scenes/fetched/armadillo.glb scenes/fetched/2CylinderEngine.glb
  fi
  [ -d /tmp/tripla_rays/$m ] || $B --scene $scene --gen-rays /tmp/tripla_rays/$m --gen-only --validate 16 >/dev/null
  for rep in $reps; do
    for sp in 0 0.3; do
      for q in medium high; do
        $B --scene $scene --rays /tmp/tripla_rays/$m --bvh wide8 --isect planes --threads 1 --runs 5 \
           --validate 64 --min-agreement 0.999 --embree-quality $q --spatial-splits $sp \
           --json $out/${m}_sp${sp}_${q}_$rep.json > $out/${m}_sp${sp}_${q}_$rep.log
      done
    done
  done
done
python3 $out/table.py $out
