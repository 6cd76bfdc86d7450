#!/usr/bin/env bash
# tools/check_layers.py must fail where it should, or its run on the source tree (ctest
# tripla_layers) proves nothing: on tiny trees under a scratch folder it must exit 1 with the
# violation named for an upward include, a same-rank include, a relative include and an
# area without a rank, and exit 0 on a tree whose includes point down. The exact message is
# required, so a crash (Python's exit code is 1 too) cannot pass for a violation.
# Usage: check_layers_test.sh CHECK_LAYERS_PY
set -u
script=$1
. "$(dirname "$0")/check_lib.sh"
check_tree() { python3 "$script" "$work/$1/core"; }

# tree <name> <file> <line>...: writes core/<file> with the given lines in a fresh tree
# whose other areas hold a plain header each.
tree() {
    local name=$1 file=$2
    shift 2
    mkdir -p "$work/$name/core/math" "$work/$name/core/geom" "$work/$name/core/scene"
    printf '#pragma once\n' >"$work/$name/core/math/vec.h"
    printf '#pragma once\n#include "math/vec.h"\n' >"$work/$name/core/geom/ray.h"
    printf '#pragma once\n#include "geom/ray.h"\n#include "math/vec.h"\n' \
        >"$work/$name/core/scene/mesh.h"
    mkdir -p "$(dirname "$work/$name/core/$file")"
    printf '%s\n' "$@" >"$work/$name/core/$file"
}

tree clean geom/hit.h '#pragma once' '#include "geom/ray.h"' '#include "math/vec.h"' \
    '#include <vector>' '#include "vec_local.h"'
expect_run 0 "points to its own area or below" check_tree clean

tree up geom/hit.h '#pragma once' '#include "math/vec.h"' '#include "scene/mesh.h"'
expect_run 1 "core/geom/hit.h:3: area 'geom' includes 'scene/mesh.h' (rank 3 above rank 1)" \
    check_tree up
# One violation only: the downward include on line 2 is not reported.
check "one violation in the upward tree" \
    sh -c '[ "$(python3 "$1" "$2" 2>/dev/null | wc -l)" -eq 1 ]' sh "$script" "$work/up/core"

tree same geom/hit.h '#include "sampling/sampler.h"'
mkdir -p "$work/same/core/sampling"
expect_run 1 \
    "core/geom/hit.h:1: area 'geom' includes 'sampling/sampler.h' (rank 1, the same as rank 1" \
    check_tree same

tree relative scene/light.h '#include "../geom/ray.h"'
expect_run 1 "core/scene/light.h:1: area 'scene' includes '../geom/ray.h' by a relative path" \
    check_tree relative

tree unknown physics/gravity.h '#pragma once'
expect_run 1 "core/physics: area 'physics' has no rank" check_tree unknown

expect_run 2 "is not a directory" python3 "$script" "$work/no_such_tree"

finish
