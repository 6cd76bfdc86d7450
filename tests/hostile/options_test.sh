#!/usr/bin/env bash
# Hostile command lines, third pass (group `options`): float options that are not finite,
# environments and exposures that overflow, preview formats, merges of parts rendered with
# other options, and the Slurm script's checks of frame names and option forms. One ctest
# entry per item (tripla_hostile3_options_<item>, tests/hostile/options.cmake). Every refusal
# is asserted with its exit code, its one-line message, and that nothing was written.
# Usage: options_test.sh ITEM TRIPLA SOURCE_DIR
set -u
item=$1
tripla=$2
source_dir=$3
. "$(dirname "$0")/../app/check_lib.sh"
cornell=$source_dir/scenes/cornell-box.gltf
gen() { python3 "$(dirname "$0")/options_gen.py" "$1" "$cornell" "$work"; }
hostile_gen() { python3 "$source_dir/tests/app/hostile_gen.py" "$1" "$cornell" "$work"; }
# `timeout` turns a hang into exit 124; the sanitize presets raise TRIPLA_TEST_HANG_SECONDS.
expect() {
    local want=$1 text=$2; shift 2
    expect_run "$want" "$text" timeout "${TRIPLA_TEST_HANG_SECONDS:-60}" "$tripla" "$@"
}
one_line() { check "one line on stderr, got: $(cat "$work/err")" test "$(wc -l <"$work/err")" -eq 1; }
out=$work/out.d
mkdir "$out"
no_outputs() { check "files left in $out: $(ls -A "$out")" test -z "$(ls -A "$out")"; }
fast=(--spp 1 --width 16 --height 12)
# A render's outputs, all in $out: a refusal must leave none of them.
outputs=(-o "$out/x.exr" --preview "$out/x.png" --report "$out/x.json")

case $item in
08)  # Every float option refuses NaN, +-inf and values past float's range, exit 2, one line.
    # The =VALUE form: CLI11 would read a separate "-inf" as an option name.
    for bad in nan NaN -nan inf -inf infinity 1e39 -1e39; do
        for option in --exposure --env-scale --env-rotate --time-limit; do
            expect 2 "$option: '$bad' is not a finite" "$cornell" "${outputs[@]}" "${fast[@]}" "$option=$bad"
            one_line
        done
        expect 2 "--env: '$bad' is not a finite number" "$cornell" "${outputs[@]}" "${fast[@]}" "--env=1,$bad,1"
        one_line
    done
    expect 2 "--exposure: '65' must be in [-64, 64]" "$cornell" "${outputs[@]}" "${fast[@]}" --exposure 65
    expect 2 "--exposure: 'x' is not a number" "$cornell" "${outputs[@]}" "${fast[@]}" --exposure x
    expect 2 "--time-limit: '0' must be > 0" "$cornell" "${outputs[@]}" "${fast[@]}" --time-limit 0
    expect 2 "--env-rotate: '2e6' must be in [-1e+06, 1e+06]" "$cornell" "${outputs[@]}" "${fast[@]}" --env-rotate 2e6
    expect 2 "--env-scale: '-1' must be >= 0" "$cornell" "${outputs[@]}" "${fast[@]}" --env-scale -1
    no_outputs
    # Finite values within the bounds still render.
    expect 0 "wrote" "$cornell" "${outputs[@]}" "${fast[@]}" --exposure -1.5 --env 0.1,0.2,0.3 --env-scale 2 \
        --env-rotate -30 --time-limit 100
    ;;
09)  # An environment that overflows once scaled is refused, not dropped: constant exit 2, map exit 1.
    expect 2 "--env 3e38,3e38,3e38 --env-scale 10: the scaled radiance overflows a float" \
        "$cornell" "${outputs[@]}" "${fast[@]}" --env 3e38,3e38,3e38 --env-scale 10
    one_line
    expect 2 "--env 1,1,3.4e38 --env-scale 1.01: the scaled radiance overflows" \
        "$cornell" "${outputs[@]}" "${fast[@]}" --env 1,1,3.4e38 --env-scale 1.01
    map=$(gen env_bright_exr)
    expect 1 "$map: its brightest texel 3e+38 times --env-scale 10 overflows a float" \
        "$cornell" "${outputs[@]}" "${fast[@]}" --env "$map" --env-scale 10
    one_line
    no_outputs
    # Within float's range the environment lights the scene: a brighter background.
    expect 0 "wrote" "$cornell" -o "$work/dark.exr" "${fast[@]}"
    expect 0 "wrote" "$cornell" -o "$work/lit.exr" "${fast[@]}" --env 3e37,3e37,3e37 --env-scale 10
    check "the scaled constant environment lights the image" \
        sh -c "! idiff -fail 0 -warn 0 '$work/dark.exr' '$work/lit.exr' >/dev/null"
    expect 0 "environment 8x4" "$cornell" -o "$work/map.exr" "${fast[@]}" --env "$map" --env-scale 1
    ;;
10)  # An exposure that overflows float fails the run: exit 1, one line with the count, nothing written.
    scene=$(hostile_gen light_1e30)
    size=(--width 24 --height 24 --spp 2)
    expect 1 "--exposure 45: " "$scene" "${outputs[@]}" "${size[@]}" --exposure 45
    one_line
    check "the message counts the pixels: $(cat "$work/err")" \
        grep -qE "[0-9]+ of 576 pixels overflow a float once scaled by 2\^45" "$work/err"
    no_outputs
    # The largest exposure the message names fits: every pixel finite.
    fits=$(sed -n 's/.*fits up to --exposure \([0-9.-]*\)).*/\1/p' "$work/err")
    check "the message names an exposure that fits: $(cat "$work/err")" test -n "$fits"
    expect 0 "wrote" "$scene" -o "$work/fits.exr" "${size[@]}" --exposure "${fits:-0}"
    oiiotool "$work/fits.exr" --printstats >"$work/stats" 2>&1
    check "no infinite pixel at --exposure $fits: $(grep -E 'InfCount|NanCount' "$work/stats")" \
        grep -q "InfCount: 0 0 0" "$work/stats"
    check "no NaN pixel at --exposure $fits" grep -q "NanCount: 0 0 0" "$work/stats"
    # merge writes no such pixel either: a part holding inf (an older tripla's overflowed
    # exposure, made here by oiiotool, which keeps the metadata and the data window) is refused.
    part=("$cornell" --width 16 --height 12 --spp 1)
    expect 0 "wrote" "${part[@]}" -o "$work/top.exr" --crop 0,0,16,6
    expect 0 "wrote" "${part[@]}" -o "$work/bottom.exr" --crop 0,6,16,12
    oiiotool "$work/top.exr" --mulc 1e39 -d float -o "$work/inf.exr"
    expect 1 "inf.exr: 96 pixels hold an R, G or B value that is not finite (NaN or inf)" \
        merge "$work/inf.exr" "$work/bottom.exr" -o "$out/m.exr" --report "$out/m.json"
    one_line
    no_outputs
    expect 0 "2 parts" merge "$work/top.exr" "$work/bottom.exr" -o "$work/m.exr"
    ;;
11)  # The preview is written in the format its name asks for (PNG, JPEG, TIFF), as 8-bit
    # sRGB; linear or unknown formats are refused at once (exit 2), nothing written.
    for name in p.exr p.hdr p.bmp p.txt p; do
        expect 2 "--preview $out/$name: the preview is an 8-bit sRGB image: name it .png, .jpg, .jpeg, .tif or .tiff" \
            "$cornell" -o "$out/x.exr" "${fast[@]}" --preview "$out/$name"
        one_line
    done
    no_outputs
    preview() { expect 0 "wrote" "$cornell" -o "$work/$1.exr" "${fast[@]}" --seed 7 --preview "$work/$1"; }
    magic() { od -An -tx1 -N4 "$1" | tr -d ' \n'; }
    for name in p.png p.jpg p.JPEG p.tif p.tiff; do preview "$name"; done
    check "p.png is PNG: $(magic "$work/p.png")" test "$(magic "$work/p.png")" = 89504e47
    check "p.jpg is JPEG: $(magic "$work/p.jpg")" test "$(magic "$work/p.jpg" | cut -c1-6)" = ffd8ff
    check "p.JPEG is JPEG: $(magic "$work/p.JPEG")" test "$(magic "$work/p.JPEG" | cut -c1-6)" = ffd8ff
    check "p.tif is TIFF: $(magic "$work/p.tif")" test "$(magic "$work/p.tif")" = 49492a00 -o "$(magic "$work/p.tif")" = 4d4d002a
    check "p.tiff is TIFF" test "$(magic "$work/p.tiff")" = "$(magic "$work/p.tif")"
    # Read back: 8-bit RGB of the same size, and the same sRGB values as the PNG (TIFF is
    # lossless: equal; JPEG within its compression's error).
    for name in p.png p.jpg p.tif; do
        iinfo "$work/$name" >"$work/info" 2>&1
        check "$name reads back as 16 x 12, 3 channel, uint8: $(cat "$work/info")" \
            grep -q "16 x *12, 3 channel, uint8" "$work/info"
    done
    check "the TIFF holds the PNG's values" idiff -fail 0 -warn 0 "$work/p.png" "$work/p.tif"
    # JPEG subsamples colour, so single pixels of a 1-spp render move far; the mean stays
    # close: 0.025 here, where the same pixels encoded linearly (no sRGB curve) are off by 0.098.
    idiff "$work/p.png" "$work/p.jpg" >"$work/diff" 2>&1
    mean=$(sed -n 's/.*Mean error = \([0-9.e+-]*\).*/\1/p' "$work/diff")
    check "the JPEG holds the PNG's values, mean error ${mean:-?} < 0.05: $(cat "$work/diff")" \
        awk -v m="${mean:-1}" 'BEGIN { exit !(m < 0.05) }'
    ;;
12)  # Parts rendered with other --instancing (or --bvh-quality) are refused by merge,
    # exit 1, one line naming the option and both values; nothing written.
    scene=$(gen instanced_pair)
    part=("$scene" --width 24 --height 16 --spp 2)
    expect 0 "wrote" "${part[@]}" -o "$work/top.exr" --crop 0,0,24,8
    expect 0 "wrote" "${part[@]}" -o "$work/bottom.exr" --crop 0,8,24,16
    expect 0 "wrote" "${part[@]}" -o "$work/bottom_off.exr" --crop 0,8,24,16 --instancing off
    expect 0 "wrote" "${part[@]}" -o "$work/bottom_high.exr" --crop 0,8,24,16 --bvh-quality high
    expect 1 "bottom_off.exr: instancing off differs from $work/top.exr's auto: parts of different renders" \
        merge "$work/top.exr" "$work/bottom_off.exr" -o "$out/m.exr"
    one_line
    expect 1 "bottom_high.exr: bvh quality high differs from $work/top.exr's fast" \
        merge "$work/top.exr" "$work/bottom_high.exr" -o "$out/m.exr"
    one_line
    no_outputs
    expect 0 "2 parts" merge "$work/top.exr" "$work/bottom.exr" -o "$work/m.exr"
    # The reason it matters: the two modes give different images of this scene.
    expect 0 "wrote" "${part[@]}" -o "$work/whole_auto.exr"
    expect 0 "wrote" "${part[@]}" -o "$work/whole_off.exr" --instancing off
    check "instancing auto and off render differently here" \
        sh -c "! idiff -fail 0 -warn 0 '$work/whole_auto.exr' '$work/whole_off.exr' >/dev/null"
    ;;
13 | 14)  # tools/slurm/submit_render.sh against a fake sbatch: the checks before submitting.
    bin=$work/bin
    mkdir "$bin"
    # sbatch prints a job id and logs its arguments; squeue knows no job.
    printf '#!/bin/sh\necho "$*" >>"%s/sbatch.log"\necho 42\n' "$work" >"$bin/sbatch"
    printf '#!/bin/sh\nexit 0\n' >"$bin/squeue"
    chmod +x "$bin/sbatch" "$bin/squeue"
    submit() {
        local want=$1 text=$2; shift 2
        rm -rf "$work/shared"
        expect_run "$want" "$text" env PATH="$bin:$PATH" "$source_dir/tools/slurm/submit_render.sh" \
            --dir "$work/shared" --tripla "$tripla" "$@"
    }
    mkdir -p "$work/a.v1" "$work/b.v1" "$work/c"
    for f in a.v1/frame b.v1/frame a.v1/other.gltf c/other.glb; do cp "$cornell" "$work/$f"; done
    rows=(--width 16 --height 12)
    if [ "$item" = 13 ]; then
        # Frames are named by part_name.sh's frame_stem: "frame" for both of these.
        submit 2 "two frames are named frame: the frames' outputs would collide" \
            "$work/a.v1/frame" "$work/b.v1/frame" -- "${rows[@]}"
        one_line
        submit 2 "two frames are named other" "$work/a.v1/other.gltf" "$work/c/other.glb" -- "${rows[@]}"
        cp "$cornell" "$work/c/.gltf"
        submit 2 "$work/c/.gltf: a frame is named after its file without the extension" "$work/c/.gltf" -- "${rows[@]}"
        check "nothing submitted after a refusal" test ! -e "$work/sbatch.log"
        # Distinct names submit, and the parts go where the tasks will write them.
        submit 0 "merge job 42" "$work/a.v1/frame" "$work/a.v1/other.gltf" -- "${rows[@]}"
        check "8 parts submitted: $(cat "$work/sbatch.log")" grep -q -- "--array=0,1,2,3,4,5,6,7 " "$work/sbatch.log"
        . "$work/shared/job.env"
        . "$source_dir/tools/slurm/part_name.sh"
        check "frame 0's parts are under parts/frame: $(part_path "$work/shared" "${SCENES[0]}" 0)" \
            test "$(part_path "$work/shared" "${SCENES[0]}" 0)" = "$work/shared/parts/frame/rows-0-3.exr"
    else
        # Options the script sets itself are refused in every form CLI11 takes.
        for bad in --time-limit=1 "--time-limit 1" --output=x.exr -ox.exr "-o x.exr" -f -fo --force \
            --force=true --threads=2 --crop=0,0,1,1 --sample-range=0,1 --report=r.json --preview=p.png; do
            read -r -a words <<<"$bad"
            submit 2 "${words[0]}: " "$work/a.v1/frame" -- "${rows[@]}" "${words[@]}"
            one_line
        done
        check "nothing submitted after a refusal" test ! -e "$work/sbatch.log"
        # The values it reads, in both forms.
        submit 2 "--width abc: want a positive integer" "$work/a.v1/frame" -- --width=abc --height 12
        submit 2 "--parts 4: more bands than the 3 rows" "$work/a.v1/frame" -- --width=16 --height=3
        submit 2 "--parts 4: more sample ranges than the 2 samples" --split samples "$work/a.v1/frame" -- --spp=2
        submit 2 "--parts 4: more sample ranges than the 2 samples" --split=samples "$work/a.v1/frame" -- --spp 2
        # A value is not an option: --camera's value "-of" is not -o or -f.
        submit 0 "merge job 42" --parts=2 "$work/a.v1/frame" -- --width=16 --height 12 --camera -of
        check "2 parts submitted: $(cat "$work/sbatch.log")" grep -q -- "--array=0,1 " "$work/sbatch.log"
    fi
    ;;
*)
    echo "options_test.sh: unknown item $item" >&2
    exit 2
    ;;
esac
finish
