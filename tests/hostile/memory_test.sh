#!/usr/bin/env bash
# Memory past --max-memory (items 05-07) and legitimate scenes under the default budget (rule),
# one ctest entry per item (tripla_hostile3_memory_NN_<name>, tests/hostile/memory.cmake).
# Inputs come from memory_gen.py. Every hostile case runs under /usr/bin/time -v and asserts
# the exit code, one line on stderr naming the file and the reason, and a peak RSS within
# --max-memory plus the allowance (ALLOWANCE_MIB, tests/hostile/memory.cmake).
# Usage: memory_test.sh ITEM TRIPLA SCENES_DIR ALLOWANCE_MIB
set -u
item=$1
tripla=$2
scenes=$3
allowance_mib=$4
. "$(dirname "$0")/../app/check_lib.sh"
. "$(dirname "$0")/../app/peak_rss_lib.sh"
gen() { python3 "$(dirname "$0")/memory_gen.py" "$1" "$scenes/cornell-box.gltf" "$work"; }
cornell=$scenes/cornell-box.gltf
out=$work/out.d
mkdir "$out"
fast=(--spp 1 --width 16)

no_outputs() { check "files left in $out: $(ls -A "$out")" test -z "$(ls -A "$out")"; }

case $item in
05)  # An EXR header that claims gigabytes: refused before OpenEXR allocates them.
    f=$(gen exr_string_claims_2g)
    claim="claims_2g.exr: cannot read as OpenEXR: header attribute 'comment' (string) claims 2147483647 bytes, but only"
    bounded 1 "$claim" 100 merge "$f" -o "$out/m.exr"
    bounded 1 "$claim" 100 "$cornell" --env "$f" -o "$out/e.exr" "${fast[@]}"
    no_outputs
    # 150 MiB that the file does hold, over a 100 MiB budget (a sparse file).
    f=$(gen exr_string_holds_150m)
    bounded 1 "holds_150m.exr: cannot read as OpenEXR: header attribute 'comment' (string) claims 150 MiB, bringing what the header makes OpenEXR allocate to 150 MiB, over the memory limit of 100 MiB (--max-memory)" \
        100 merge "$f" -o "$out/m.exr"
    bounded 1 "holds_150m.exr: is 157287" 100 "$cornell" --env "$f" -o "$out/e.exr" "${fast[@]}"
    no_outputs
    # The same header check passes a valid part and a valid map at that budget.
    bounded 0 "wrote" 100 "$cornell" -o "$out/part.exr" "${fast[@]}"
    bounded 0 "wrote" 100 merge "$out/part.exr" -o "$out/m.exr"
    bounded 0 "environment 16x16" 100 "$cornell" --env "$out/m.exr" -o "$out/e.exr" "${fast[@]}"
    # Tiled, mipmapped, PIZ and multi-part files (OpenImageIO's, the fuzz target's seeds).
    for m in tiled mip piz multi; do
        bounded 0 "; environment " 100 "$cornell" --env "$scenes/../tests/fuzz/corpus/exr/$m.exr" -o "$out/e.exr" \
            "${fast[@]}" --force
    done
    ;;
06)  # 10 million zeros in `extras` (20 MB of JSON): the parse is estimated before it is built.
    f=$(gen json_zeros_10000000)
    bounded 1 "zeros_10000000.gltf: the parsed JSON (10000508 values, 342 object members) needs an estimated 2.09 GiB" \
        100 --info "$f"
    bounded 1 "zeros_10000000.gltf: the parsed JSON" 100 "$f" -o "$out/z.exr" "${fast[@]}"
    no_outputs
    # A tenth of it loads with room for its estimate (about 215 MB of RSS for 219 MiB).
    f=$(gen json_zeros_1000000)
    bounded 1 "zeros_1000000.gltf: the parsed JSON (1000508 values, 342 object members) needs an estimated 214 MiB" \
        200 --info "$f"
    bounded 0 "triangles" 240 --info "$f"
    ;;
07)  # One million nodes drawing one mesh: estimated before tinygltf and the walk build them.
    f=$(gen nodes_1000000)
    bounded 1 "nodes_1000000.gltf: the parsed JSON (3000454 values, 1000314 object members) needs an estimated" \
        200 --info "$f"
    bounded 1 "nodes_1000000.gltf: " 200 "$f" -o "$out/n.exr" "${fast[@]}"
    no_outputs
    # A tenth of them loads and renders instanced with room for the estimate (221 MiB; about
    # 98 MB of RSS).
    f=$(gen nodes_100000)
    bounded 1 "nodes_100000.gltf: tinygltf's 100000 nodes (456 B each) needs an estimated 87 MiB" 150 --info "$f"
    bounded 0 "100000 instances of 1 meshes" 240 "$f" -o "$out/n.exr" "${fast[@]}"
    ;;
08)  # A Draco stream whose connectivity header claims 40 million faces in 26 bytes, in a
    # one-triangle primitive: refused from the header before libdraco assigns its corner table
    # (24 bytes a face, 960 MB).
    f=$(gen draco_faces_40000000)
    bounded 1 "draco_faces_40000000.gltf: mesh 0 primitive 0 (KHR_draco_mesh_compression): the Draco stream in bufferView 0 claims 40000000 triangles, but indices accessor 1 has count 3 (1 triangles)" \
        64 --info "$f"
    bounded 1 "draco_faces_40000000.gltf: " 64 "$f" -o "$out/d.exr" "${fast[@]}"
    no_outputs
    # The accessors agreeing with the claim: the estimate from their counts refuses it.
    f=$(gen draco_faces_40000000_agreeing)
    bounded 1 "draco_faces_40000000_agreeing.gltf: mesh 0 primitive 0 (KHR_draco_mesh_compression) decoded (3 vertices, 40000000 triangles)" \
        64 --info "$f"
    ;;
rule)  # Legitimate scenes load under the default budget, and render at a tight one.
    for s in "$scenes"/*.gltf "$scenes"/blender/*.glb; do
        expect_run 0 "triangles" timeout "${TRIPLA_TEST_HANG_SECONDS:-60}" "$tripla" --info "$s"
    done
    bounded 0 "wrote" 64 "$cornell" -o "$out/c.exr" "${fast[@]}"
    bounded 0 "wrote" 64 "$scenes/instanced.gltf" -o "$out/i.exr" "${fast[@]}"
    ;;
*)
    echo "unknown item $item"
    exit 2
    ;;
esac
finish
