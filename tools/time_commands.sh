#!/bin/bash
# Times the README's two commands on a clean clone of one revision, step by step, as
# docs/performance.md ("Build and test time") reports them: the first command's build
# (`cmake --workflow --preset release`), then the test command's steps (install_deps,
# fetch_scenes --no-npm, configure + build + ctest of `ci` and of `sanitize-ci`), each under
# /usr/bin/time (Debian package `time`). Packages are assumed installed (install_deps then
# does nothing).
# Usage: tools/time_commands.sh REVISION [WORK_DIR]   (prints one line per step:
#        name, exit code, wall seconds, user and sys CPU seconds)
set -u
rev=$1
work=${2:-/tmp/tripla-time-$rev}
repo=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$work"
git clone -q "$repo" "$work" && cd "$work" && git checkout -q "$rev" || exit 1
export CI=true
step() {
    local name=$1; shift
    local t0; t0=$(date +%s.%N)
    /usr/bin/time -f "%U %S" -o "$work/$name.cpu" "$@" >"$work/$name.log" 2>&1
    local rc=$?
    echo "$name rc=$rc wall $(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') cpu $(cat "$work/$name.cpu")"
    return $rc
}
step release cmake --workflow --preset release
step install tools/install_deps.sh && step fetch tools/fetch_scenes.sh --no-npm &&
    step ci_configure cmake --preset ci && step ci_build cmake --build --preset ci &&
    step ci_test ctest --preset ci &&
    step san_configure cmake --preset sanitize-ci && step san_build cmake --build --preset sanitize-ci &&
    step san_test ctest --preset sanitize-ci
