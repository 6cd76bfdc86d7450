#!/usr/bin/env bash
# End-to-end checks of the tripla command line as a user meets it: help, exit codes, clear
# errors that name the file, and no output file after a failure. Usage: cli_test.sh TRIPLA SCENES_DIR
set -u
tripla=$1
scenes=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
checks=0

expect() {  # expect <exit code> <text the stderr must contain> <args...>
    local want=$1 text=$2
    shift 2
    checks=$((checks + 1))
    "$tripla" "$@" >"$work/out" 2>"$work/err"
    local got=$?
    if [ "$got" -ne "$want" ] || ! grep -qF -- "$text" "$work/err" "$work/out"; then
        echo "FAIL: tripla $* -> exit $got (want $want), output:"
        cat "$work/err" "$work/out"
        failures=$((failures + 1))
    fi
}

expect 0 "Usage:" --help
expect 0 "tripla 0.1.0" --version
expect 2 "--spp" --spp 0
expect 2 "--isect" --isect nope
expect 2 "File does not exist" "$work/missing.gltf"
expect 2 "name it .exr" "$scenes/cornell-box.gltf" -o "$work/x.png"

printf '{"asset": {"version": "2.0"}, "buffers": [' >"$work/bad.gltf"
expect 1 "bad.gltf" "$work/bad.gltf" -o "$work/bad.exr"
checks=$((checks + 1)); [ -e "$work/bad.exr" ] && { echo "FAIL: bad input left $work/bad.exr"; failures=$((failures + 1)); }

expect 1 "does not exist" "$scenes/cornell-box.gltf" -o "$work/no/such/dir/x.exr"
expect 1 "camera" "$scenes/cornell-box.gltf" -o "$work/cam.exr" --camera 7

# A real render: then refusing to overwrite it, then replacing it with --force.
expect 0 "wrote" "$scenes/cornell-box.gltf" -o "$work/ok.exr" --spp 1 --width 16 --report "$work/r.json" --aov albedo,depth
checks=$((checks + 1)); [ -s "$work/ok.exr" ] && [ -s "$work/r.json" ] || { echo "FAIL: no image or report"; failures=$((failures + 1)); }
before=$(cksum <"$work/ok.exr")
expect 1 "exists already" "$scenes/cornell-box.gltf" -o "$work/ok.exr" --spp 1 --width 16
checks=$((checks + 1)); [ "$(cksum <"$work/ok.exr")" = "$before" ] || { echo "FAIL: existing output changed"; failures=$((failures + 1)); }
expect 0 "wrote" "$scenes/cornell-box.gltf" -o "$work/ok.exr" --spp 1 --width 16 --force
expect 0 "triangles" --info "$scenes/cornell-box.gltf"
checks=$((checks + 1)); ls "$work" | grep -q tmp && { echo "FAIL: temporary files left: $(ls "$work")"; failures=$((failures + 1)); }

echo "$((checks - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
