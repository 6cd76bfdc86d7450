#!/usr/bin/env bash
# Each optimiser variant in scenes/packed (tools/gen_scenes/packed.sh) renders what its
# uncompressed original renders. Not bit-identical: quantised positions (at most 0.03 mm in
# the Cornell box, 0.3 mm in normal-map; gltf_compression_test.cpp) and normals move some
# hits, and a moved hit takes a different path from then on. The bound: at the original's
# seed, a variant differs from the original by less than a quarter of the original's own
# seed-to-seed noise (rel_mse, and rel_mse of 8 x 8 block means, as tripla_image_diff measures
# them), and each channel's mean by less than 0.5 % (the Cornell box's seed-to-seed noise is
# 0.7 %). Measured (64 px wide, 32 spp): variants 4e-5 .. 9e-4 against noise 8.7e-3 (Cornell
# box) and 6e-5 .. 1.7e-4 against 8e-2 (normal-map).
# normal-map-q-draco.glb is Draco over KHR_mesh_quantization's normalized accessors.
# Usage: packed_image_test.sh TRIPLA IMAGE_DIFF SCENES_DIR
set -u
tripla=$1
diff=$2
scenes=$3
. "$(dirname "$0")/../../app/check_lib.sh"

render() {  # render <scene> <out.exr> <seed>
    "$tripla" "$1" -o "$2" --spp 32 --width 64 --seed "$3" >"$work/render.log" 2>&1 ||
        { checks=$((checks + 1)); fail "could not render $1: $(cat "$work/render.log")"; return 1; }
}
metric() {  # metric <name> <image_diff output file>
    awk -v name="$1" '$1 == name { print $2 }' "$2"
}

for original in cornell-box.gltf blender/normal-map.glb; do
    name=$(basename "${original%.*}")
    render "$scenes/$original" "$work/$name-1.exr" 1 || continue
    render "$scenes/$original" "$work/$name-2.exr" 2 || continue
    "$diff" "$work/$name-2.exr" "$work/$name-1.exr" --block 8 >"$work/noise.txt"
    max_rel=$(awk -v x="$(metric rel_mse "$work/noise.txt")" 'BEGIN { print x / 4 }')
    max_block=$(awk -v x="$(metric block_rel_mse "$work/noise.txt")" 'BEGIN { print x / 4 }')
    variants=("" -c -cc -cf -draco)
    [ "$name" = normal-map ] && variants+=(-q-draco)
    for variant in "${variants[@]}"; do
        file=$scenes/packed/$name$variant.glb
        render "$file" "$work/$name$variant-packed.exr" 1 || continue
        checks=$((checks + 1))
        if ! "$diff" "$work/$name$variant-packed.exr" "$work/$name-1.exr" --block 8 --max-rel-mse "$max_rel" \
            --max-block-rel-mse "$max_block" --max-mean-ratio 0.005 >"$work/diff.txt" 2>&1; then
            fail "$file against $original (noise: rel_mse $max_rel x 4, block $max_block x 4):"
            cat "$work/diff.txt"
        fi
    done
done

# A -cf file (meshopt used, not required; the views' own bytes in its .fallback.bin) with its
# first meshopt stream corrupted: read from the fallback, with one warning naming the
# bufferView, and the image is the uncorrupted file's bit for bit (the fallback holds exactly
# what the stream decodes to).
cp "$scenes/packed/cornell-box-cf.fallback.bin" "$work/"
python3 - "$scenes/packed/cornell-box-cf.glb" "$work/cornell-box-cf.glb" <<'PY'
import json, struct, sys
b = bytearray(open(sys.argv[1], "rb").read())
n = struct.unpack_from("<I", b, 12)[0]
doc = json.loads(b[20:20 + n])
at = 20 + n + 8 + doc["bufferViews"][0]["extensions"]["EXT_meshopt_compression"].get("byteOffset", 0)
b[at] = 0  # the vertex stream's header byte (0xa0)
open(sys.argv[2], "wb").write(b)
PY
if render "$scenes/packed/cornell-box-cf.glb" "$work/cf.exr" 1 && render "$work/cornell-box-cf.glb" "$work/cf-corrupt.exr" 1; then
    checks=$((checks + 1))
    grep -qF "bufferView 0 (EXT_meshopt_compression): cannot decode: its header names an encoding version meshoptimizer 0.18 does not decode; read from its fallback in buffer 1 instead" "$work/render.log" ||
        { fail "the corrupt -cf file rendered without the fallback's warning:"; cat "$work/render.log"; }
    checks=$((checks + 1))
    "$diff" "$work/cf-corrupt.exr" "$work/cf.exr" --block 8 --max-rel-mse 0 --max-block-rel-mse 0 --max-mean-ratio 0 \
        >"$work/diff.txt" 2>&1 || { fail "the corrupt -cf file's image differs from the file's:"; cat "$work/diff.txt"; }
fi
finish
