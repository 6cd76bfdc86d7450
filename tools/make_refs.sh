#!/usr/bin/env bash
# Regenerates the image regression references (tests/regression/refs/*.exr, half float,
# 64x64..96x72, 14-17 kB each) with the case table of tests/regression/regression_case.cpp.
# Refuses to replace existing references unless given --force. Takes ~4 min on 2 cores.
#
#   tools/make_refs.sh [--force] [--case NAME] [BUILD_DIR]     (default BUILD_DIR: build/ci)
#
# Afterwards, re-measure the noise the thresholds come from and update
# regression_case.cpp and tests/regression/README.md if it moved:
#   BUILD_DIR/tests/regression/tripla_regression_refs noise --pairs 8
set -euo pipefail
cd "$(dirname "$0")/.."
args=()
build=build/ci
while [[ $# -gt 0 ]]; do
    case "$1" in
        --force|-f) args+=(--force) ;;
        --case) args+=(--case "$2"); shift ;;
        -*) echo "make_refs.sh: unknown option $1" >&2; exit 2 ;;
        *) build="$1" ;;
    esac
    shift
done
if [[ ! -f "$build/CMakeCache.txt" ]]; then
    # The ci preset's settings: references and tests use the default ISA (STYLE.md sec. 9).
    cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTRIPLA_ASSERTS=ON >/dev/null
fi
cmake --build "$build" --target tripla_regression_refs
exec "$build/tests/regression/tripla_regression_refs" make "${args[@]}"
