#!/bin/sh
# Where a render's cycles go: perf record of one tripla command, grouped into trace / sample /
# light sampling / shade / film / BVH build / start-up (categories.py). A benchmark, never a
# test; the targets are trace >= 60 %, sampler < 5 %.
#   tools/profile_render/profile.sh [TRIPLA] [-- tripla arguments]
# Default: the profiled command, build/release/app/tripla scenes/cornell-box.gltf --spp 64
# --width 256 --height 256 --threads 1 --max-depth 64. Needs perf (Debian package linux-perf).
set -eu
here=$(dirname "$0")
tripla=${1:-build/release/app/tripla}
[ $# -gt 0 ] && shift
[ "${1:-}" = "--" ] && shift
if [ $# -eq 0 ]; then
    set -- scenes/cornell-box.gltf --spp 64 --width 256 --height 256 --threads 1 --max-depth 64
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
perf record -q -F 999 -o "$out/perf.data" "$tripla" "$@" -o "$out/image.exr" >/dev/null 2>"$out/stderr" ||
    { cat "$out/stderr" >&2; exit 1; }
perf report -i "$out/perf.data" --no-children --sort symbol --stdio 2>/dev/null | python3 "$here/categories.py"
