#!/usr/bin/env bash
# Regenerates scenes/blender/*.glb (Blender 3.4's glTF exporter) and their Cycles references
# tests/regression/refs/blender/*.exr. Needs Debian's blender: tools/install_deps.sh --blender.
# The tests use the committed files; CI never runs this. Usage (from the repository root):
#   tools/blender_scenes/make_scenes.sh [--spp N] [--only NAME] [--no-render]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
command -v blender >/dev/null || { echo "make_scenes.sh: blender not found (tools/install_deps.sh --blender)" >&2; exit 1; }
exec blender -b --factory-startup --python-exit-code 1 -P "$root/tools/blender_scenes/make_scenes.py" -- \
    --out "$root/scenes/blender" --refs "$root/tests/regression/refs/blender" "$@"
