#!/usr/bin/env bash
# Writes the large optimiser variants of two fetched meshes, the files docs/rendering.md
# ("Optimised glTF") measures load time and peak memory on, by the same commands as
# tools/gen_scenes/packed.sh (which writes the small committed ones):
#   elephant.glb (libcgal-demo) and 2CylinderEngine.glb (assimp-testmodels), each:
#     <name>-q.glb      gltfpack (default): KHR_mesh_quantization
#     <name>-c.glb      gltfpack -c: + EXT_meshopt_compression (required)
#     <name>-cc.glb     gltfpack -cc: the same, higher compression (filters)
#     <name>-cf.glb     gltfpack -cf: meshopt not required, with <name>-cf.fallback.bin
#     <name>-mi.glb     gltfpack -mi: repeated meshes as EXT_mesh_gpu_instancing
#     <name>-draco.glb  glTF-Transform 4.5.1's `draco` (only with npm: --npm)
# gltfpack is optional (tools/install_deps.sh --gltfpack): without it this says so and
# writes nothing, successfully. Nothing in CI or the tests reads these files.
# Usage: packed_large.sh DIR [--npm]   (DIR holds the originals and receives the variants;
# tools/fetch_scenes.sh runs it on scenes/fetched)
set -euo pipefail
dir=${1:?usage: packed_large.sh DIR [--npm]}
use_npm=0
[ "${2:-}" = --npm ] && use_npm=1
if ! command -v gltfpack >/dev/null; then
    echo "packed_large: gltfpack not found: no large optimised variants (tools/install_deps.sh --gltfpack)"
    exit 0
fi
made=()
for name in elephant 2CylinderEngine; do
    src=$dir/$name.glb
    [ -f "$src" ] || { echo "packed_large: $src not found, skipped"; continue; }
    gltfpack -i "$src" -o "$dir/$name-q.glb" >/dev/null
    for option in c cc cf mi; do
        gltfpack -i "$src" -o "$dir/$name-$option.glb" "-$option" >/dev/null
    done
    made+=("$name-{q,c,cc,cf,mi}.glb")
    if [ "$use_npm" = 1 ] && command -v npx >/dev/null; then
        npx -y @gltf-transform/cli@4.5.1 draco "$src" "$dir/$name-draco.glb" >/dev/null
        made+=("$name-draco.glb")
    fi
done
echo "packed_large: ${made[*]:-nothing}"
