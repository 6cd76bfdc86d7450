#!/bin/sh
# Fetches the real meshes the ray benchmark uses into scenes/fetched/ (git-ignored), from
# Debian's package registry only. Packages are downloaded with apt-get (no install, no root)
# and unpacked with dpkg-deb; only the listed models are kept.
# - assimp-testmodels (5.2.5, ~20 MB .deb): the Khronos glTF 2.0 sample 2CylinderEngine.glb
#   (121,496 primIDs; not closed: open cylinders, many zero-area triangles).
# - libcgal-demo (5.5.1, ~24 MB .deb): CGAL's data/meshes, whose refined_elephant.off
#   (88,928 triangles) and armadillo.off (52,000) are closed 2-manifolds (every edge in
#   exactly two triangles), the meshes the >= 99.99 % hit-agreement target is measured on.
#   tools/off_to_glb.py converts them to .glb (system python3, standard library only).
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
out="$root/scenes/fetched"
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

if [ -d /usr/share/assimp/models/glTF2 ]; then
    src=/usr/share/assimp/models/glTF2
else
    (cd "$tmp" && apt-get download assimp-testmodels)
    dpkg-deb -x "$tmp"/assimp-testmodels_*.deb "$tmp/assimp"
    src="$tmp/assimp/usr/share/assimp/models/glTF2"
fi
cp "$src/2CylinderEngine-glTF-Binary/2CylinderEngine.glb" "$out/"

(cd "$tmp" && apt-get download libcgal-demo)
dpkg-deb -x "$tmp"/libcgal-demo_*.deb "$tmp/cgal"
tar -xzf "$tmp/cgal/usr/share/doc/libcgal-dev/data.tar.gz" -C "$tmp" \
    data/meshes/refined_elephant.off data/meshes/armadillo.off
python3 "$root/tools/off_to_glb.py" "$tmp/data/meshes/refined_elephant.off" "$out/elephant.glb"
python3 "$root/tools/off_to_glb.py" "$tmp/data/meshes/armadillo.off" "$out/armadillo.glb"
echo "scenes/fetched: $(ls "$out" | tr '\n' ' ')"
