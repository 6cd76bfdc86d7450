#!/bin/bash
# planes-local against planes at render level: whole-process CPU time of a 1-thread render,
# A/B pairs in turn (farm-bench), on the Cornell box and two fetched meshes lit by an area
# light (tools/peer_race/compose_scene.py).
set -e
cd "$(dirname "$0")/../../../.."
T=$PWD/build/release/app/tripla
python3 tools/peer_race/compose_scene.py scenes/fetched/2CylinderEngine.glb /tmp/engine_lit.gltf
python3 tools/peer_race/compose_scene.py scenes/fetched/armadillo.glb /tmp/armadillo_lit.gltf
for s in scenes/cornell-box.gltf:256:256 /tmp/engine_lit.gltf:320:240 /tmp/armadillo_lit.gltf:320:240; do
  IFS=: read -r scene w h <<<"$s"
  args="$scene --width $w --height $h --spp 32 --threads 1 --force"
  farm-bench -n 7 --timeout 400 --vs "$T $args -o /tmp/planes.exr --isect planes" -- \
    $T $args -o /tmp/planes_local.exr --isect planes-local | grep -E "cpu|A/B"
done
