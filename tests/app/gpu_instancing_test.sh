#!/usr/bin/env bash
# EXT_mesh_gpu_instancing and EXT_texture_webp through the command line, one ctest entry per
# item (tests/app/CMakeLists.txt); scenes from gpu_instancing_gen.py, not committed.
#   million     a million instances of one node: rendered within --max-memory (peak RSS
#               from /usr/bin/time -v within the budget plus ALLOWANCE_MIB), and refused in
#               one line, within its budget too, when they do not fit
#   equivalent  instances render bit-identically to the same transforms as child nodes,
#               with --instancing off and auto (idiff -fail 0)
#   webp        a file requiring EXT_texture_webp is refused in one line when OpenImageIO
#               cannot be loaded (TRIPLA_OIIO_MODULE pointing nowhere), and renders otherwise
# Usage: gpu_instancing_test.sh ITEM TRIPLA SCENES_DIR ALLOWANCE_MIB
set -u
item=$1
tripla=$2
scenes=$3
allowance_mib=$4
. "$(dirname "$0")/check_lib.sh"
. "$(dirname "$0")/peak_rss_lib.sh"
gen() { python3 "$(dirname "$0")/gpu_instancing_gen.py" "$1" "$work"; }
out=$work/out.d
mkdir "$out"
hang=${TRIPLA_TEST_HANG_SECONDS:-60}
# Under ASan, freed blocks wait in a quarantine (256 MiB by default) that no estimate counts;
# the load frees its transient arrays of a million instances, so the quarantine is kept small.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}quarantine_size_mb=32"

# same A B: the two images' pixels are equal (idiff from openimageio-tools).
same() { check "$1 and $2 differ: $(idiff -fail 0 -warn 0 "$1" "$2" 2>&1 | tail -1)" idiff -fail 0 -warn 0 -q "$1" "$2"; }

case $item in
million)
    f=$(gen gpu_1000000)
    bounded 0 "1000000 instances of 1 meshes: 12 unique triangles drawn as 12000000" 512 \
        "$f" -o "$out/m.exr" --spp 1 --width 16
    bounded 1 "gpu_1000000.gltf: " 200 "$f" -o "$out/r.exr" --spp 1 --width 16
    check "a refused render left $(ls -A "$out")" test ! -e "$out/r.exr"
    # Flattened, the copies are refused before they are made.
    bounded 1 "over the memory limit of 512 MiB (--max-memory)" 512 "$f" -o "$out/f.exr" --spp 1 --width 16 \
        --instancing off
    ;;
equivalent)
    a=$(gen gpu_300)
    b=$(gen nodes_300)
    for mode in off auto; do
        expect_run 0 "wrote" timeout "$hang" "$tripla" "$a" -o "$out/gpu_$mode.exr" --instancing $mode --spp 4 --width 96 --height 64
        expect_run 0 "wrote" timeout "$hang" "$tripla" "$b" -o "$out/nodes_$mode.exr" --instancing $mode --spp 4 --width 96 --height 64
        same "$out/gpu_$mode.exr" "$out/nodes_$mode.exr"
    done
    expect_run 0 "meshes:     1 in 300 instances" timeout "$hang" "$tripla" --info "$a"
    # The committed gltfpack -mi scene loads as instances of its meshes.
    expect_run 0 "3 meshes stored once, drawn by 14 nodes: 546 unique triangles trace as 3216" timeout "$hang" "$tripla" --info "$scenes/packed/instanced-mi.glb"
    ;;
webp)
    f=$(gen webp_required)
    expect_run 0 "wrote" timeout "$hang" "$tripla" "$f" -o "$out/w.exr" --spp 1 --width 8
    expect_run 1 "webp_required.gltf: extensionsRequired names 'EXT_texture_webp', but OpenImageIO cannot decode WebP here" \
        env TRIPLA_OIIO_MODULE=/nonexistent/libtripla_oiio.so timeout "$hang" "$tripla" "$f" -o "$out/x.exr" --spp 1 --width 8
    check "the refusal is not one line: $(cat "$work/err")" test "$(wc -l <"$work/err")" -eq 1
    check "a refused render left x.exr" test ! -e "$out/x.exr"
    ;;
*)
    echo "unknown item $item"
    exit 2
    ;;
esac
finish
