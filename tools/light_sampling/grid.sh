#!/bin/bash
# Efficiency of light-sampling variants: relMSE (relmse.sh) and instruction cost (cost.sh)
# on the Cornell box (128x128 for noise, 64x64 x 16 spp for cost) and the near light
# (160x120, 80x60). Usage: grid.sh TRIPLA IMAGE_DIFF REF_TRIPLA DIR "TAG:ENV=V,ENV=V ..." ...
# Each argument after DIR is one variant: a tag and the environment it runs with.
set -u
T=$(realpath "$1"); D=$(realpath "$2"); R=$(realpath "$3"); O=$(realpath "$4"); shift 4
here=$(cd "$(dirname "$0")" && pwd)
for variant in "$@"; do
    tag=${variant%%:*}; envs=${variant#*:}
    [ "$envs" = "$variant" ] && envs=""
    bin=$T; [ "$tag" = main ] && bin=$R
    for sc in cornell.gltf:128:128:64:64 arma-near.glb:160:120:80:60; do
        IFS=: read -r f w h cw ch <<< "$sc"
        noise=$(env ${envs//,/ } "$here/relmse.sh" "$bin" "$D" "$R" "$O" "$tag" "$O/$f" "$w" "$h")
        ir=$(cd "$O" && env ${envs//,/ } "$here/cost.sh" "$bin" "$f" "$cw" "$ch" 16)
        echo "$noise  render_Ir $ir"
    done
done
