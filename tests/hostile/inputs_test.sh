#!/usr/bin/env bash
# The inputs group of the third hostile pass, one ctest entry per item
# (tripla_hostile3_inputs_NN_<name>, tests/hostile/inputs.cmake); scenes from inputs_gen.py.
#   01  no output may be a file the scene reads (buffers, images, --env, merge's parts)
#   15  no URI may lead outside the scene's folder ('../', percent-encoded, symlinks)
#   18  a corrupt PNG texture gives one line of tripla's, nothing of libpng's
#   19  names from the file are escaped wherever they are printed
# Usage: inputs_test.sh ITEM TRIPLA SCENES_DIR
set -u
item=$1
tripla=$(realpath "$2")  # absolute: item 01 runs from inside a scene folder
scenes=$3
. "$(dirname "$0")/../app/check_lib.sh"
cornell=$scenes/cornell-box.gltf
gen() { python3 "$(dirname "$0")/inputs_gen.py" "$1" "$cornell" "$work/${2:-$1}"; }
# `timeout` turns a hang into a failure; the sanitize presets raise TRIPLA_TEST_HANG_SECONDS.
expect() {
    local want=$1 text=$2; shift 2
    expect_run "$want" "$text" timeout "${TRIPLA_TEST_HANG_SECONDS:-60}" "$tripla" "$@"
}
fast=(--spp 1 --width 16)
# No raw control byte (anything outside printable ASCII but the newline) in the last run's
# output, so the terminal shows the text as it is and cannot be driven by it.
printable_output() {
    check "raw bytes in the output: $(LC_ALL=C grep -P '[^\x20-\x7e\n]' "$work/err" "$work/out" | od -c | head -5)" \
        test -z "$(LC_ALL=C grep -P '[^\x20-\x7e\n]' "$work/err" "$work/out")"
}
# Every line on stderr is one of tripla's.
tripla_lines_only() {
    check "a line on stderr that is not tripla's: $(grep -v '^tripla: ' "$work/err")" \
        test -z "$(grep -v '^tripla: ' "$work/err")"
}

case $item in
01)  # An output onto a file the scene reads: refused after the load, before the render,
    # with --force too, however the output reaches the file; the file is left as it was.
    scene=$(gen external)
    dir=$(dirname "$scene")
    cp "$dir/tex/albedo.png" "$work/albedo.orig"
    cp "$dir/geometry.bin" "$work/geometry.orig"
    ln "$dir/tex/albedo.png" "$work/hard.png"       # a hard link
    ln -s "$dir/tex" "$work/texdir"                 # a directory reached through a symlink
    slow=(--spp 1000000 --width 64)                 # minutes if it started rendering
    image="the same file as the scene's image tex/albedo.png; it would be overwritten"
    expect 1 "--preview $dir/tex/albedo.png: $image" "$scene" -o "$work/a.exr" --preview "$dir/tex/albedo.png" --force "${slow[@]}"
    expect 1 "--preview $work/hard.png: $image" "$scene" -o "$work/a.exr" --preview "$work/hard.png" --force "${slow[@]}"
    expect 1 "--preview $work/texdir/albedo.png: $image" "$scene" -o "$work/a.exr" --preview "$work/texdir/albedo.png" --force "${slow[@]}"
    expect 1 "--report $dir/geometry.bin: the same file as the scene's buffer geometry.bin; it would be overwritten" \
        "$scene" -o "$work/a.exr" --report "$dir/geometry.bin" --force "${slow[@]}"
    # Relative paths from inside the scene's folder.
    cd "$dir" || exit 1
    expect 1 "--preview tex/albedo.png: $image" scene.gltf -o ../a.exr --preview tex/albedo.png --force "${slow[@]}"
    cd - >/dev/null || exit 1
    # The scene reads its image through a symlink inside its folder: the target counts.
    mv "$dir/tex/albedo.png" "$dir/tex/real.png"
    ln -s real.png "$dir/tex/albedo.png"
    expect 1 "--preview $dir/tex/real.png: $image" "$scene" -o "$work/a.exr" --preview "$dir/tex/real.png" --force "${slow[@]}"
    # A symlink as the output is never replaced (checked before the load).
    expect 1 "exists and is not a regular file (a symbolic link)" "$scene" -o "$work/a.exr" --preview "$dir/tex/albedo.png" --force "${slow[@]}"
    check "the texture was changed" cmp -s "$dir/tex/real.png" "$work/albedo.orig"
    check "the buffer was changed" cmp -s "$dir/geometry.bin" "$work/geometry.orig"
    check "a render output was left: $(ls "$work")" test ! -e "$work/a.exr"
    expect 0 "textures:   1 (16 texels)" --info "$scene"
    # An output that does not exist yet is not an input: the render runs.
    expect 0 "wrote" "$scene" -o "$work/a.exr" --preview "$dir/tex/new.png" "${fast[@]}"
    rm -f "$work/a.exr" "$dir/tex/new.png"
    # --env: a hard link to the map, the map through a symlinked directory, the map given
    # through a symlink.
    env=$(gen env_hdr)
    ln "$env" "$work/sky_hard.png"  # a preview name: other extensions are refused as the command line is parsed
    ln -s "$(dirname "$env")" "$work/envdir"
    ln -s "$env" "$work/sky_link.hdr"
    expect 1 "--preview $work/sky_hard.png: the same file as the input $env" \
        "$cornell" -o "$work/a.exr" --env "$env" --preview "$work/sky_hard.png" --force "${slow[@]}"
    expect 1 "--report $work/envdir/sky.hdr: the same file as the input $env" \
        "$cornell" -o "$work/a.exr" --env "$env" --report "$work/envdir/sky.hdr" --force "${slow[@]}"
    expect 1 "--report $env: the same file as the input $work/sky_link.hdr" \
        "$cornell" -o "$work/a.exr" --env "$work/sky_link.hdr" --report "$env" --force "${slow[@]}"
    # merge: an output on a part through a hard link or a symlinked directory.
    mkdir "$work/parts"
    expect 0 "wrote" "$cornell" -o "$work/parts/p1.exr" --crop 0,0,16,6 --width 16 --height 12 --spp 1
    expect 0 "wrote" "$cornell" -o "$work/parts/p2.exr" --crop 0,6,16,12 --width 16 --height 12 --spp 1
    ln "$work/parts/p2.exr" "$work/p2_hard.exr"
    ln -s "$work/parts" "$work/partsdir"
    expect 1 "--output $work/p2_hard.exr: the same file as the input $work/parts/p2.exr" \
        merge "$work/parts/p1.exr" "$work/parts/p2.exr" -o "$work/p2_hard.exr" --force
    expect 1 "--report $work/partsdir/p1.exr: the same file as the input $work/parts/p1.exr" \
        merge "$work/parts/p1.exr" "$work/parts/p2.exr" -o "$work/m.exr" --report "$work/partsdir/p1.exr" --force
    check "a merge output was left" test ! -e "$work/m.exr"
    ;;
15)  # URIs that lead outside the scene's folder are refused, naming the URI; inside, links
    # and percent-encoded names work.
    refused="leads outside the scene's folder; refused"
    expect 1 "uri '../../../outside/secret.bin' $refused" --info "$(gen escape_../../../outside/secret.bin up)"
    expect 1 "uri '../../../outside/secret.bin' $refused" "$work/up/a/b/c/scene.gltf" -o "$work/x.exr" "${fast[@]}"
    check "an output was written" test ! -e "$work/x.exr"
    # Percent-encoded: tinygltf decodes %2E%2E%2F to ../ before the check sees it.
    expect 1 "uri '../../../outside/secret.bin' $refused" --info "$(gen 'escape_%2E%2E%2F..%2F..%2Foutside%2Fsecret.bin' encoded)"
    expect 1 "uri '/etc/hostname' $refused" --info "$(gen escape_%2Fetc%2Fhostname encoded_absolute)"
    expect 1 "uri 'sub/../../x.bin' $refused" --info "$(gen escape_sub/../../x.bin down_up)"
    expect 1 "uri '../../../../../../../../../../../../proc/self/environ' $refused" \
        --info "$(gen escape_../../../../../../../../../../../../proc/self/environ proc)"
    # An image: refused too (not a missing texture rendered without it).
    expect 1 "uri '../../../outside/a.png' $refused" --info "$(gen escape_image)"
    # A symlink inside the folder that resolves outside it is refused; one inside is followed.
    scene=$(gen link_outside)
    expect 1 "uri 'geometry.bin' resolves to $(realpath "$work/link_outside/outside/secret.bin"), outside the scene's folder $(realpath "$work/link_outside/scene") (symlinks are followed only within it); refused" \
        --info "$scene"
    ln -s /proc/self/environ "$(dirname "$scene")/environ.bin"
    sed -i 's/"geometry.bin"/"environ.bin"/' "$scene"
    expect 1 "uri 'environ.bin' resolves to /proc/" --info "$scene"
    expect 0 "triangles:  32" --info "$(gen link_inside)"
    # The scene's folder itself reached through a symlink: its files are inside it.
    ln -s "$work/link_inside/scene" "$work/scene_link"
    expect 0 "triangles:  32" --info "$work/scene_link/scene.gltf"
    # Percent-encoded names inside the folder (glTF 2.0 3.3: URIs are RFC 3986).
    expect 0 "textures:   1 (16 texels)" --info "$(gen percent)"
    ;;
18)  # A corrupt PNG texture: tripla's one-line warning, no libpng text.
    scene=$(gen corrupt_png)
    want="image 0 ('tex/broken.png'): cannot decode image: PNG read error: IHDR: Read error: hit end of file; the factor is used alone"
    expect 0 "tripla: warning: $scene: $want" "$scene" -o "$work/x.exr" "${fast[@]}"
    check "libpng's text on stderr: $(cat "$work/err")" test -z "$(grep -i libpng "$work/err")"
    tripla_lines_only
    expect 0 "warning:    $want" --info "$scene"
    check "libpng's text in --info: $(cat "$work/err" "$work/out")" test -z "$(grep -i libpng "$work/err" "$work/out")"
    check "stderr of --info not empty: $(cat "$work/err")" test ! -s "$work/err"
    # Each line of --info is "key: ..." or an indented entry: a warning cut in two is not.
    check "a line of --info that is not a key's: $(grep -vE '^([a-z]+( [a-z]+)?: |  )' "$work/out")" \
        test -z "$(grep -vE '^([a-z]+( [a-z]+)?: |  )' "$work/out")"
    ;;
19)  # Names with a newline and ESC sequences: escaped in --info, warnings and errors.
    scene=$(gen control_names)
    expect 0 "[0] perspective 'evil\\x0aname\\x1b[31mRED\\x1b[2J' eye" --info "$scene"
    printable_output
    check "light name not escaped: $(cat "$work/out")" grep -qF 'point       evil\x0aname\x1b[31mRED\x1b[2J at' "$work/out"
    check "image name not escaped: $(cat "$work/out")" grep -qF "name = [evil\\x0aname\\x1b[31mRED\\x1b[2J]" "$work/out"
    check "uri not escaped: $(cat "$work/out")" grep -qF "image 0 ('missing\\x0a\\x1b[2J.png') is missing" "$work/out"
    expect 0 "image 0 ('missing\\x0a\\x1b[2J.png') is missing or empty" "$scene" -o "$work/x.exr" "${fast[@]}"
    printable_output
    tripla_lines_only
    # merge's messages quote the parts' metadata: parts through either camera differ in it.
    crop=(--width 16 --height 12 --spp 1)
    expect 0 "wrote" "$scene" -o "$work/p0.exr" --crop 0,0,16,6 "${crop[@]}" --camera 0
    expect 0 "wrote" "$scene" -o "$work/p1.exr" --crop 0,6,16,12 "${crop[@]}" --camera 1
    expect 1 "$work/p1.exr: camera second\x1b[2J differs from $work/p0.exr's evil\x0aname\x1b[31mRED\x1b[2J" \
        merge "$work/p0.exr" "$work/p1.exr" -o "$work/m.exr"
    printable_output
    # Errors: a URI with control bytes that leads outside the folder.
    sed -i 's/"uri": "missing[^"]*"/"uri": "..\/\\u001b[2J\\n.png"/' "$scene"
    expect 1 "uri '../\\x1b[2J\\x0a.png' leads outside the scene's folder; refused" --info "$scene"
    printable_output
    ;;
*)
    echo "unknown item $item"
    exit 2
    ;;
esac
finish
