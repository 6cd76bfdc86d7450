#!/bin/sh
# Fetches the real meshes the ray benchmark uses into scenes/fetched/ (git-ignored), from a
# package registry only: Debian's assimp-testmodels (5.2.5, ~40 MB .deb) ships the Khronos
# glTF 2.0 sample 2CylinderEngine.glb (121,496 primIDs) among its test files. The package
# is downloaded with apt-get (no install, no root) and only the glTF2 models are kept.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
out="$root/scenes/fetched"
mkdir -p "$out"
if [ -d /usr/share/assimp/models/glTF2 ]; then
    src=/usr/share/assimp/models/glTF2
else
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    (cd "$tmp" && apt-get download assimp-testmodels)
    dpkg-deb -x "$tmp"/assimp-testmodels_*.deb "$tmp/x"
    src="$tmp/x/usr/share/assimp/models/glTF2"
fi
cp "$src/2CylinderEngine-glTF-Binary/2CylinderEngine.glb" "$out/"
echo "scenes/fetched: $(ls "$out" | tr '\n' ' ')"
