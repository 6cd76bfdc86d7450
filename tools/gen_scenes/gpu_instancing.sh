#!/usr/bin/env bash
# Writes scenes/packed/instanced-mi*.glb: scenes/instanced.gltf as `gltfpack -mi` writes it,
# its repeated meshes as EXT_mesh_gpu_instancing nodes (ROTATION as normalized shorts), for
# tests/app/gpu_instancing_test.sh and the image comparison in docs/rendering.md
# ("Instancing").
#   instanced-mi.glb      gltfpack -mi: + KHR_mesh_quantization (both required)
#   instanced-mi-noq.glb  gltfpack -mi -noq: float vertex attributes, EXT_mesh_gpu_instancing alone
#   instanced-mi-cc.glb   gltfpack -mi -cc: + EXT_meshopt_compression with its filters, ROTATION
#                         through QUATERNION, TRANSLATION and SCALE through EXPONENTIAL, normals
#                         OCTAHEDRAL (tests/unit/scene/gltf_compression_test.cpp)
# Needs Debian's gltfpack 0.18 (tools/install_deps.sh --gltfpack); the tests use the
# committed files. Run from anywhere: tools/gen_scenes/gpu_instancing.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$root/scenes/packed"
gltfpack -i "$root/scenes/instanced.gltf" -o "$root/scenes/packed/instanced-mi.glb" -mi
gltfpack -i "$root/scenes/instanced.gltf" -o "$root/scenes/packed/instanced-mi-noq.glb" -mi -noq
gltfpack -i "$root/scenes/instanced.gltf" -o "$root/scenes/packed/instanced-mi-cc.glb" -mi -cc
