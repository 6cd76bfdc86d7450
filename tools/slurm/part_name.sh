# Which part task K renders and where it goes, shared by submit_render.sh and the tasks
# (sourced after DIR/job.env). Part k of PARTS covers rows [k H / P, (k + 1) H / P) or
# samples [k S / P, (k + 1) S / P): integer division, so the parts tile the frame exactly.

# part_args K: sets PART_ARGS (tripla's --crop or --sample-range) and PART_NAME.
part_args() {
    local k=$1
    if [ "$SPLIT" = rows ]; then
        local y0=$((k * HEIGHT / PARTS)) y1=$(((k + 1) * HEIGHT / PARTS))
        PART_ARGS=(--crop "0,$y0,$WIDTH,$y1")
        PART_NAME="rows-$y0-$y1"
    else
        local first=$((k * SPP / PARTS)) end=$(((k + 1) * SPP / PARTS))
        PART_ARGS=(--sample-range "$first,$((end - first))")
        PART_NAME="samples-$first-$((end - first))"
    fi
}

# frame_stem SCENE: the frame's name, its scene file's name without the extension.
frame_stem() { local b; b=$(basename "$1"); echo "${b%.*}"; }

# part_path DIR SCENE K: the part's EXR (run in $(...), it sets nothing in the caller).
part_path() {
    part_args "$3"
    echo "$1/parts/$(frame_stem "$2")/$PART_NAME.exr"
}
