#!/usr/bin/env bash
# End-to-end checks of the tripla command line as a user meets it: help, exit codes, clear
# errors that name the file, and no output file after a failure. Usage: cli_test.sh TRIPLA SCENES_DIR
set -u
tripla=$1
scenes=$2
. "$(dirname "$0")/check_lib.sh"
expect() { local want=$1 text=$2; shift 2; expect_run "$want" "$text" "$tripla" "$@"; }

expect 0 "Usage:" --help
expect 0 "tripla 0.1.0" --version
expect 2 "--spp" --spp 0
expect 2 "--isect" --isect nope
expect 2 "File does not exist" "$work/missing.gltf"
expect 2 "name it .exr" "$scenes/cornell-box.gltf" -o "$work/x.png"

printf '{"asset": {"version": "2.0"}, "buffers": [' >"$work/bad.gltf"
expect 1 "bad.gltf" "$work/bad.gltf" -o "$work/bad.exr"
check "bad input left $work/bad.exr" test ! -e "$work/bad.exr"

expect 1 "does not exist" "$scenes/cornell-box.gltf" -o "$work/no/such/dir/x.exr"
expect 1 "camera" "$scenes/cornell-box.gltf" -o "$work/cam.exr" --camera 7

# A real render: then refusing to overwrite it, then replacing it with --force.
expect 0 "wrote" "$scenes/cornell-box.gltf" -o "$work/ok.exr" --spp 1 --width 16 --report "$work/r.json" --aov albedo,depth
check "no image or report" test -s "$work/ok.exr" -a -s "$work/r.json"
before=$(cksum <"$work/ok.exr")
expect 1 "exists already" "$scenes/cornell-box.gltf" -o "$work/ok.exr" --spp 1 --width 16
check "existing output changed" test "$(cksum <"$work/ok.exr")" = "$before"
expect 0 "wrote" "$scenes/cornell-box.gltf" -o "$work/ok.exr" --spp 1 --width 16 --force
expect 0 "triangles" --info "$scenes/cornell-box.gltf"
expect 2 "--bvh-quality" "$scenes/cornell-box.gltf" --bvh-quality best
expect 0 "wrote" "$scenes/materials.gltf" -o "$work/hq.exr" --spp 1 --width 16 --bvh-quality high --report "$work/hq.json"
check "the report names the high BVH quality" grep -q '"quality": *"high"' "$work/hq.json"
# --integrator (render/integrator_choice.h): the one that rendered is in the report; auto
# renders batched for every BSDF class, the glTF BSDF included.
expect 2 "--integrator" "$scenes/cornell-box.gltf" --integrator stream
expect 0 "batched: lanes" "$scenes/cornell-box.gltf" -o "$work/batched.exr" --spp 1 --width 16 --integrator batched --report "$work/batched.json"
check "the report names the batched integrator" grep -q '"used": *"batched"' "$work/batched.json"
expect 0 "batched: lanes" "$scenes/cornell-box.gltf" -o "$work/auto.exr" --spp 1 --width 16 --report "$work/auto.json"
check "auto renders a Lambertian scene batched" grep -q '"used": *"batched"' "$work/auto.json"
check "the report gives the lane utilisation" grep -q '"lane_utilisation"' "$work/batched.json"
expect 0 "batched: lanes" "$scenes/materials.gltf" -o "$work/gltf_auto.exr" --spp 1 --width 16 --report "$work/gltf_auto.json"
check "auto renders the glTF BSDF batched" grep -q '"used": *"batched"' "$work/gltf_auto.json"
expect 0 "wrote" "$scenes/materials.gltf" -o "$work/gltf_path.exr" --spp 1 --width 16 --integrator path --report "$work/gltf_path.json"
check "the report names the per-path loop when asked for" grep -q '"used": *"path"' "$work/gltf_path.json"
expect 0 "batched: lanes" "$scenes/materials.gltf" -o "$work/gltf_batched.exr" --spp 1 --width 16 --integrator batched --report "$work/gltf_batched.json"
check "batched renders the glTF BSDF when asked for" grep -q '"used": *"batched"' "$work/gltf_batched.json"
# --light-pick (render/light_pick.h): a bad value is refused; alias and bvh are both wired
# (on the many-light scene they pick differently, so the images differ).
expect 2 "--light-pick" "$scenes/cornell-box.gltf" --light-pick best
expect 0 "wrote" "$scenes/many-lights.gltf" -o "$work/lp_alias.exr" --spp 1 --width 16 --light-pick alias
expect 0 "wrote" "$scenes/many-lights.gltf" -o "$work/lp_bvh.exr" --spp 1 --width 16 --light-pick bvh
check "--light-pick alias and bvh render different noise" test "$(cksum <"$work/lp_alias.exr")" != "$(cksum <"$work/lp_bvh.exr")"
# --light-units and --exposure (scene/light_units.h, image/exposure.h).
expect 2 "--light-units" "$scenes/materials.gltf" --light-units candela
expect 2 "--shading" "$scenes/materials.gltf" --shading blender
expect 0 "shading:    cycles" --info "$scenes/materials.gltf" --shading cycles
expect 2 "--exposure" "$scenes/materials.gltf" --exposure 100
expect 2 "--exposure" "$scenes/materials.gltf" --exposure bright
expect 0 "40980 cd = 60 W/sr" --info "$scenes/materials.gltf"
expect 0 "40980 W/sr = 40980 W/sr" --info "$scenes/materials.gltf" --light-units radiometric
expect 0 "wrote" "$scenes/cornell-box.gltf" -o "$work/ev0.exr" --spp 1 --width 16
# A malformed KHR_texture_transform: exit 1, one line naming the file and the field.
printf '{"asset": {"version": "2.0"}, "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform": {"offset": "left"}}}}}]}' >"$work/tt.gltf"
expect 1 "tt.gltf: wrong type: materials[0].pbrMetallicRoughness.baseColorTexture.extensions.KHR_texture_transform.offset must be an array of 2 numbers" --info "$work/tt.gltf"
check "more than one line on stderr: $(cat "$work/err")" test "$(wc -l <"$work/err")" -eq 1
expect 0 "wrote" "$scenes/cornell-box.gltf" -o "$work/ev2.exr" --spp 1 --width 16 --exposure 2
check "temporary files left: $(ls -a "$work")" test -z "$(ls -a "$work" | grep tmp)"

finish
