#!/usr/bin/env bash
# The exit codes and outputs of tripla_image_diff as a user meets them: 0 within the
# thresholds, 1 over a threshold or unusable input (naming the file), 2 a bad command line.
# Usage: image_diff_test.sh TRIPLA IMAGE_DIFF SCENES_DIR
set -u
tripla=$1
diff=$2
scenes=$3
. "$(dirname "$0")/check_lib.sh"
expect() { local want=$1 text=$2; shift 2; expect_run "$want" "$text" "$diff" "$@"; }

render() {  # render <out.exr> <seed> <width>
    "$tripla" "$scenes/cornell-box.gltf" -o "$1" --spp 2 --width "$3" --seed "$2" >/dev/null 2>&1 ||
        { echo "FAIL: could not render $1"; exit 1; }
}
render "$work/a.exr" 1 32
render "$work/a2.exr" 1 32
render "$work/b.exr" 2 32
render "$work/small.exr" 1 16

expect 0 "rel_mse" "$work/a.exr" "$work/a2.exr" --max-rel-mse 0 --error-png "$work/err.png"
check "no error picture" test -s "$work/err.png"
expect 1 "rel_mse" "$work/a.exr" "$work/b.exr" --max-rel-mse 1e-9
expect 0 "rel_mse" "$work/a.exr" "$work/b.exr" --max-rel-mse 10
expect 1 "small.exr" "$work/small.exr" "$work/a.exr"
expect 1 "missing.exr" "$work/missing.exr" "$work/a.exr"
expect 2 "reference" "$work/a.exr"
expect 2 "--max-rel-mse" "$work/a.exr" "$work/b.exr" --max-rel-mse -1

finish
