#!/usr/bin/env bash
# Writes scenes/packed/: two of tripla's own scenes as glTF optimisers write them, for the
# loader's KHR_mesh_quantization, EXT_meshopt_compression and KHR_draco_mesh_compression
# tests (tests/unit/scene/gltf_compression_test.cpp) and the image test beside them.
#   cornell-box.gltf (no textures) and blender/normal-map.glb (a base-colour texture and a
#   normal map), each:
#     <name>.glb        gltfpack (default): KHR_mesh_quantization (required)
#     <name>-c.glb      gltfpack -c: + EXT_meshopt_compression (required)
#     <name>-cc.glb     gltfpack -cc: the same, higher compression (filters on normals)
#     <name>-cf.glb     gltfpack -cf: meshopt not required, with <name>-cf.fallback.bin
#     <name>-draco.glb  glTF-Transform's `draco` (KHR_draco_mesh_compression, required;
#                       gltfpack cannot write Draco and Debian's draco tools write no glTF)
#   and normal-map-q-draco.glb: glTF-Transform's `draco` of gltfpack's normal-map.glb, Draco
#   over KHR_mesh_quantization's integer and normalized accessors (both required).
# Needs Debian's gltfpack 0.18 (tools/install_deps.sh --gltfpack) and npx (npm) for glTF-Transform
# 4.5.1; the tests use the committed files, so CI needs neither. Run from anywhere:
#   tools/gen_scenes/packed.sh
# Then validate each file once: npx gltf-validator scenes/packed/<file> (the results are in
# scenes/README.md, "packed/").
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$root/scenes/packed
mkdir -p "$out"
cd "$out"
for source in cornell-box.gltf blender/normal-map.glb; do
    name=$(basename "${source%.*}")
    gltfpack -i "$root/scenes/$source" -o "$name.glb"
    for option in c cc cf; do
        gltfpack -i "$root/scenes/$source" -o "$name-$option.glb" "-$option"
    done
    npx -y @gltf-transform/cli@4.5.1 draco "$root/scenes/$source" "$name-draco.glb"
done
npx -y @gltf-transform/cli@4.5.1 draco normal-map.glb normal-map-q-draco.glb
