#!/usr/bin/env bash
# The exit codes and outputs of tripla_image_diff as a user meets them: 0 within the
# thresholds, 1 over a threshold or unusable input (naming the file), 2 a bad command line.
# Usage: image_diff_test.sh TRIPLA IMAGE_DIFF SCENES_DIR
set -u
tripla=$1
diff=$2
scenes=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
checks=0

expect() {  # expect <exit code> <text the output must contain> <args...>
    local want=$1 text=$2
    shift 2
    checks=$((checks + 1))
    "$diff" "$@" >"$work/out" 2>"$work/err"
    local got=$?
    if [ "$got" -ne "$want" ] || ! grep -qF -- "$text" "$work/err" "$work/out"; then
        echo "FAIL: tripla_image_diff $* -> exit $got (want $want), output:"
        cat "$work/err" "$work/out"
        failures=$((failures + 1))
    fi
}

render() {  # render <out.exr> <seed> <width>
    "$tripla" "$scenes/cornell-box.gltf" -o "$1" --spp 2 --width "$3" --seed "$2" >/dev/null 2>&1 ||
        { echo "FAIL: could not render $1"; exit 1; }
}
render "$work/a.exr" 1 32
render "$work/a2.exr" 1 32
render "$work/b.exr" 2 32
render "$work/small.exr" 1 16

expect 0 "rel_mse" "$work/a.exr" "$work/a2.exr" --max-rel-mse 0 --error-png "$work/err.png"
checks=$((checks + 1)); [ -s "$work/err.png" ] || { echo "FAIL: no error picture"; failures=$((failures + 1)); }
expect 1 "rel_mse" "$work/a.exr" "$work/b.exr" --max-rel-mse 1e-9
expect 0 "rel_mse" "$work/a.exr" "$work/b.exr" --max-rel-mse 10
expect 1 "small.exr" "$work/small.exr" "$work/a.exr"
expect 1 "missing.exr" "$work/missing.exr" "$work/a.exr"
expect 2 "reference" "$work/a.exr"
expect 2 "--max-rel-mse" "$work/a.exr" "$work/b.exr" --max-rel-mse -1

echo "$((checks - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
