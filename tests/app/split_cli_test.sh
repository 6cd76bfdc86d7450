#!/usr/bin/env bash
# End-to-end checks of split renders through the command line: --crop and --sample-range
# parts, `tripla merge` back to the single render (idiff, from openimageio-tools), its
# refusals naming the files, and no output after a failed merge.
# Usage: split_cli_test.sh TRIPLA SCENES_DIR
set -u
tripla=$1
scenes=$2
. "$(dirname "$0")/check_lib.sh"

expect() { local want=$1 text=$2; shift 2; expect_run "$want" "$text" "$tripla" "$@"; }

same_pixels() {  # same_pixels <a.exr> <b.exr> <absolute tolerance>
    checks=$((checks + 1))
    if ! idiff -fail "$3" -warn "$3" "$1" "$2" >"$work/idiff" 2>&1; then
        fail "$1 and $2 differ by more than $3:"
        cat "$work/idiff"
    fi
}

scene=$scenes/cornell-box.gltf
common=(--spp 6 --width 40 --height 30 --seed 3)
d=$work

# Bad parts: one-line errors, exit 2, before any rendering.
expect 2 "outside the 40 x 30 image" "$scene" -o "$d/x.exr" "${common[@]}" --crop 0,0,41,10
expect 2 "empty region" "$scene" -o "$d/x.exr" "${common[@]}" --crop 5,0,5,10
expect 2 "--crop" "$scene" -o "$d/x.exr" "${common[@]}" --crop 0,0,10
expect 2 "--sample-range 4,3" "$scene" -o "$d/x.exr" "${common[@]}" --sample-range 4,3
expect 2 "at least one sample" "$scene" -o "$d/x.exr" "${common[@]}" --sample-range 1,0
checks=$((checks + 1)); [ -e "$d/x.exr" ] && fail "a refused part left $d/x.exr"

# The single render, two crops and two sample ranges.
expect 0 "wrote" "$scene" -o "$d/full.exr" "${common[@]}" --aov albedo,depth
expect 0 "wrote" "$scene" -o "$d/top.exr" "${common[@]}" --aov albedo,depth --crop 0,0,40,13 --report "$d/top.json"
expect 0 "wrote" "$scene" -o "$d/bottom.exr" "${common[@]}" --aov albedo,depth --crop 0,13,40,30
expect 0 "wrote" "$scene" -o "$d/s0.exr" "${common[@]}" --aov albedo,depth --sample-range 0,2
expect 0 "wrote" "$scene" -o "$d/s2.exr" "${common[@]}" --aov albedo,depth --sample-range 2,4
checks=$((checks + 1)); grep -q '"region"' "$d/top.json" || fail "the part's report has no region"

expect 0 "2 parts" merge "$d/top.exr" "$d/bottom.exr" -o "$d/crops.exr" --report "$d/merged.json"
same_pixels "$d/full.exr" "$d/crops.exr" 0
checks=$((checks + 1)); grep -q '"wall_ms_slowest_part"' "$d/merged.json" || fail "no merged report"
expect 0 "2 parts" merge "$d/s2.exr" "$d/s0.exr" -o "$d/ranges.exr"
# Float rounding of values below ~10 (depth is the largest): 1e-5 is over 10 ulps there.
same_pixels "$d/full.exr" "$d/ranges.exr" 1e-5

# Refusals name the files and leave no output.
expect 1 "missing coverage" merge "$d/top.exr" -o "$d/bad.exr"
expect 1 "has no samples [2, 6) of [0, 6)" merge "$d/s0.exr" -o "$d/bad.exr"
expect 1 "overlap" merge "$d/top.exr" "$d/bottom.exr" "$d/s0.exr" -o "$d/bad.exr"
expect 0 "wrote" "$scene" -o "$d/seed4.exr" --spp 6 --width 40 --height 30 --seed 4 --aov albedo,depth --crop 0,13,40,30
expect 1 "seed4.exr: seed 4 differs from $d/top.exr's 3" merge "$d/top.exr" "$d/seed4.exr" -o "$d/bad.exr"
# --exposure and --light-units are part of what a render is.
expect 0 "wrote" "$scene" -o "$d/ev1.exr" "${common[@]}" --aov albedo,depth --crop 0,13,40,30 --exposure 1
expect 1 "ev1.exr: exposure 0x1p+0 differs from $d/top.exr's 0x0p+0" merge "$d/top.exr" "$d/ev1.exr" -o "$d/bad.exr"
expect 0 "wrote" "$scene" -o "$d/radio.exr" "${common[@]}" --aov albedo,depth --crop 0,13,40,30 --light-units radiometric
expect 1 "radio.exr: light units radiometric differs from $d/top.exr's photometric" merge "$d/top.exr" "$d/radio.exr" -o "$d/bad.exr"
expect 0 "wrote" "$scene" -o "$d/cycles.exr" "${common[@]}" --aov albedo,depth --crop 0,13,40,30 --shading cycles
expect 1 "cycles.exr: shading cycles differs from $d/top.exr's gltf" merge "$d/top.exr" "$d/cycles.exr" -o "$d/bad.exr"
oiiotool --pattern constant:color=1,1,1 40x30 3 -d float -o "$d/plain.exr"
expect 1 "plain.exr: not a tripla render part" merge "$d/top.exr" "$d/plain.exr" -o "$d/bad.exr"
# A merged image is a whole render: merging it with a part of the same render overlaps.
expect 1 "overlap" merge "$d/crops.exr" "$d/top.exr" -o "$d/bad.exr"
checks=$((checks + 1)); [ -e "$d/bad.exr" ] && fail "a refused merge left $d/bad.exr"
expect 2 "name it .exr" merge "$d/top.exr" "$d/bottom.exr" -o "$d/bad.png"
expect 2 "File does not exist" merge "$d/top.exr" "$d/nope.exr" -o "$d/bad.exr"
expect 2 "--output" merge "$d/top.exr" "$d/bottom.exr"
expect 1 "exists already" merge "$d/top.exr" "$d/bottom.exr" -o "$d/crops.exr"
expect 0 "wrote" merge "$d/top.exr" "$d/bottom.exr" -o "$d/crops.exr" --force
checks=$((checks + 1)); ls -a "$d" | grep -q tmp && fail "temporary files left: $(ls -a "$d")"

finish
