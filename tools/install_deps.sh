#!/usr/bin/env bash
# The one installer of tripla's build and test dependencies, all from Debian 12 packages.
# Idempotent: it installs only what is missing and does nothing when all is present.
set -euo pipefail

packages=(
    cmake ninja-build g++ pkg-config
    libtinygltf-dev libopenimageio-dev openimageio-tools libopenexr-dev
    libtbb-dev libgtest-dev libgmock-dev libcli11-dev nlohmann-json3-dev
    libgmp-dev libmpfr-dev libembree-dev
    # The glTF loader's decoders of EXT_meshopt_compression (meshoptimizer 0.18) and
    # KHR_draco_mesh_compression (Draco 1.5.5).
    libmeshoptimizer-dev libdraco-dev
    python3
    # glTF 2.0 fixtures (Khronos samples, malformed files) for the loader tests, and
    # 2CylinderEngine.glb, the reference scene of ../shared/RAYS.md (20 MB).
    assimp-testmodels
    # clang 14 with libFuzzer and the sanitizer runtimes: the test command's second build
    # (the sanitize-ci preset: the test suite under ASan + UBSan, and the fuzz targets;
    # tests/fuzz/README.md). About 40 MB of packages (apt-cache show).
    clang-14 libclang-rt-14-dev
    # GNU time: /usr/bin/time -v measures the peak RSS of the memory tests
    # (tests/hostile/memory_test.sh).
    time
)
# --plot: also python3-matplotlib, which only tools/study_isect/plot.py needs (no test): on a
# fresh Debian 12 it brings 66 packages (numpy, scipy, sympy, the Boost and Python headers),
# 80.6 MB to download and 503 MB installed, against 367 MB and 1555 MB for all the rest
# (`apt-get -s -o Dir::State::status=<empty file> install`), which CI paid at every run.
# (Google Benchmark, libbenchmark-dev, is left out: nothing includes or finds it.)
# --fuzz: also clang-format-14 (the committed .clang-format); clang 14 itself is installed
# always now. Not needed to build or test, so CI does without it.
# --blender: Debian's Blender 3.4 (about 400 MB installed), which only tools/blender_scenes
# needs to regenerate scenes/blender and its Cycles references. The tests use the committed
# files, so CI does without it.
# --gltfpack: meshoptimizer's gltfpack, which only tools/gen_scenes/packed.sh needs to
# regenerate scenes/packed (its Draco files also need npx); the tests use the committed files.
for option in "$@"; do
    case "$option" in
        --plot) packages+=(python3-matplotlib) ;;
        --fuzz) packages+=(clang-format-14) ;;
        --blender) packages+=(blender) ;;
        --gltfpack) packages+=(gltfpack) ;;
        *) echo "install_deps: unknown option '$option' (expected --plot, --fuzz, --blender or --gltfpack)" >&2; exit 1 ;;
    esac
done

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "install_deps: all ${#packages[@]} packages present"
    exit 0
fi

echo "install_deps: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
