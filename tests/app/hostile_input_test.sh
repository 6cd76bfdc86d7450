#!/usr/bin/env bash
# Fifteen kinds of hostile input (items 01-15) and bad environment maps (16), one ctest entry
# per item (tripla_hostile_NN_<name>, tests/app/CMakeLists.txt). Inputs come from hostile_gen.py.
# Every case asserts the exit code, the message, and that no output or temporary is left.
# Usage: hostile_input_test.sh ITEM TRIPLA SCENES_DIR
set -u
item=$1
tripla=$2
scenes=$3
. "$(dirname "$0")/check_lib.sh"
gen() { python3 "$(dirname "$0")/hostile_gen.py" "$1" "$scenes/cornell-box.gltf" "$work"; }
# `timeout` turns a hang into exit 124, so a case that blocks fails instead of stalling CI.
# TRIPLA_TEST_HANG_SECONDS: the sanitize test presets raise it (CMakePresets.json), since under
# ASan item 04's 2 GiB of copied instances take 17 s of CPU, over a minute on a loaded machine.
expect() {
    local want=$1 text=$2; shift 2
    expect_run "$want" "$text" timeout "${TRIPLA_TEST_HANG_SECONDS:-60}" "$tripla" "$@"
}
# Nothing but the inputs in the scratch folder: no output, no hidden temporary (.NAME.tripla-*).
out=$work/out.d
mkdir "$out"
no_outputs() { check "files left in $out: $(ls -A "$out")" test -z "$(ls -A "$out")"; }
cornell=$scenes/cornell-box.gltf
fast=(--spp 1 --width 16)

case $item in
01)  # Crash on nested JSON: refused before tinygltf's recursive parse.
    f=$(gen nested_json)
    expect 1 "deeper than 512 levels" --info "$f"
    expect 1 "nested.gltf" "$f" -o "$out/x.exr" "${fast[@]}"
    no_outputs
    ;;
02)  # Unbounded read of the scene: only regular files, read up to a limit.
    expect 1 "is not a regular file (it is a character device)" --info /dev/zero
    ln -s /dev/zero "$work/zero.gltf"
    expect 1 "zero.gltf: is not a regular file" --info "$work/zero.gltf"
    mkfifo "$work/fifo.gltf"
    expect 1 "is not a regular file (it is a FIFO)" --info "$work/fifo.gltf"
    f=$(gen buffer_dev_zero)
    expect 1 "mesh.bin : is not a regular file (it is a character device)" --info "$f"
    expect 1 "buffer_dev_zero.gltf" "$f" -o "$out/x.exr" "${fast[@]}"
    no_outputs
    ;;
03)  # Endless read through the scene hash: an unused image on /dev/zero.
    f=$(gen unused_image_dev_zero)
    expect 0 "wrote" "$f" -o "$out/x.exr" "${fast[@]}"
    check "no image written" test -s "$out/x.exr"
    expect 0 "zero.png : is not a regular file" "$f" -o "$out/y.exr" "${fast[@]}"
    rm -f "$out"/*
    ;;
04)  # Small inputs, big memory: estimated before allocating, refused past --max-memory.
    f=$(gen four_textures)
    # One 2048^2 image behind four textures: decoded once (64 MiB of texels + 48 MiB while
    # decoding) fits 200 MiB; four decodes would need 4 x 64 MiB.
    expect 0 "textures:   1 (4194304 texels)" --info "$f" --max-memory 200M
    expect 1 "(2048 x 2048 texels) needs an estimated 112 MiB" --info "$f" --max-memory 100M
    f=$(gen huge_count)
    expect 1 "over the memory limit of 1.00 GiB (--max-memory)" --info "$f" --max-memory 1G
    f=$(gen instanced)
    # 100k triangles drawn by 5,000 nodes: copied (--instancing off), 5.2 GB, refused by the
    # estimate; instanced (the default), the mesh is stored once and renders.
    # 512M: the copies are refused after ~0.5 GiB of them (2G took 64 s under ASan).
    expect 1 "over the memory limit of 512 MiB (--max-memory)" "$f" -o "$out/i.exr" --max-memory 512M --instancing off
    expect 0 "5000 instances of 1 meshes" "$f" -o "$out/i.exr" --max-memory 512M "${fast[@]}"
    rm -f "$out"/*
    f=$(gen exr_claims_30000)
    expect 1 "claims.exr (30000 x 30000 x 4 channels) needs an estimated 13 GiB" \
        merge "$f" -o "$out/m.exr" --max-memory 4G
    expect 1 "over the memory limit" merge "$f" -o "$out/m.exr"
    expect 1 "render needs an estimated" "$cornell" -o "$out/x.exr" --width 32768 --height 32768 --max-memory 8G
    no_outputs
    ;;
05)  # Temporary files: none left by SIGINT, SIGTERM or a file-size limit.
    # Run in the background without `timeout`, so that the signal reaches tripla itself.
    for sig in INT TERM; do
        "$tripla" "$cornell" -o "$out/s.exr" --spp 1000000 --width 64 2>"$work/err" &
        pid=$!
        sleep 1
        kill -s $sig $pid
        wait $pid
        rc=$?
        want=$([ $sig = INT ] && echo 130 || echo 143)
        check "SIG$sig: exit $rc, want $want" test $rc -eq "$want"
        check "SIG$sig message: $(cat "$work/err")" grep -q "(SIG$sig); unfinished outputs discarded" "$work/err"
        no_outputs
    done
    # SIGKILL: tests/hostile/outputs_test.sh 03, at every step of the commit (the process
    # stopped there deterministically) and at moments spread over a render with AOVs, a
    # report and a preview.
    # ulimit -f (in 1 KiB blocks in bash): SIGXFSZ is ignored, the write fails with a message.
    (ulimit -f 4; "$tripla" "$cornell" -o "$out/u.exr" --spp 1 --width 64 --preview "$out/u.png") \
        >"$work/log" 2>&1
    rc=$?
    check "ulimit -f: exit $rc, want 1: $(cat "$work/log")" test $rc -eq 1
    check "ulimit -f message: $(cat "$work/log")" grep -q "File too large" "$work/log"
    no_outputs
    ;;
06)  # Two outputs on one path, or an output on an input: refused before any work.
    slow=(--spp 1000000 --width 64)  # would take minutes if it started rendering
    # The preview must be named .png, .jpg or .tif: a symlink of that name makes it the EXR.
    touch "$work/x.exr"
    ln -s "$work/x.exr" "$work/x.png"
    expect 1 "--preview $work/x.png: the same file as --output $work/x.exr" \
        "$cornell" -o "$work/x.exr" --preview "$work/x.png" --force "${slow[@]}"
    expect 1 "--report $out/x.exr: the same file as --output" "$cornell" -o "$out/x.exr" --report "$out/x.exr" "${slow[@]}"
    expect 1 "the same file as --output" "$cornell" -o "$out/x.exr" --report "$out/./x.exr" "${slow[@]}"
    expect 0 "wrote" "$cornell" -o "$work/p1.exr" --crop 0,0,16,6 --width 16 --height 12 --spp 1
    expect 0 "wrote" "$cornell" -o "$work/p2.exr" --crop 0,6,16,12 --width 16 --height 12 --spp 1
    expect 1 "--report $out/g.exr: the same file as --output" merge "$work/p1.exr" "$work/p2.exr" -o "$out/g.exr" --report "$out/g.exr"
    expect 1 "the same file as the input $work/p2.exr" merge "$work/p1.exr" "$work/p2.exr" -o "$out/g.exr" --report "$work/p2.exr" --force
    expect 1 "the same file as the input" merge "$work/p1.exr" "$work/p2.exr" -o "$work/p1.exr" --force
    no_outputs
    ;;
07)  # Every output checked before rendering; all written, then committed together.
    slow=(--spp 1000000 --width 64)
    # A preview format is a matter of the command line: refused as it is parsed (exit 2).
    expect 2 "--preview $out/p.txt: the preview is an 8-bit sRGB image: name it .png" \
        "$cornell" -o "$out/x.exr" --preview "$out/p.txt" "${slow[@]}"
    expect 1 "--report /proc/x.json: cannot create a file in /proc" "$cornell" -o "$out/x.exr" --report /proc/x.json "${slow[@]}"
    mkdir "$work/d.exr" "$work/r.json"
    expect 1 "--output $work/d.exr: is a directory" "$cornell" -o "$work/d.exr" --force "${slow[@]}"
    expect 1 "--report $work/r.json: is a directory" "$cornell" -o "$out/x.exr" --report "$work/r.json" --force "${slow[@]}"
    check "no message says Success: $(cat "$work/err")" test -z "$(grep Success "$work/err")"
    no_outputs
    ;;
08)  # A failed write is reported and leaves nothing: no 0-byte preview, no "wrote".
    (ulimit -f 8; "$tripla" "$cornell" -o "$out/a.exr" --preview "$out/p.png" --spp 1 --width 128) >"$work/log" 2>&1
    rc=$?
    check "exit $rc, want 1: $(cat "$work/log")" test $rc -eq 1
    check "reported as written: $(cat "$work/log")" test -z "$(grep wrote "$work/log")"
    check "write failure not named: $(cat "$work/log")" grep -q "write failed" "$work/log"
    no_outputs
    ;;
09)  # --force replaces only regular files.
    mkfifo "$work/fifo.json"
    expect 1 "--report $work/fifo.json: exists and is not a regular file (a special file)" \
        "$cornell" -o "$out/x.exr" --report "$work/fifo.json" --force "${fast[@]}"
    ln -s /proc/self/fd/1 "$work/stdout.json"
    expect 1 "--report $work/stdout.json: exists and is not a regular file (a symbolic link)" \
        "$cornell" -o "$out/x.exr" --report "$work/stdout.json" --force "${fast[@]}"
    if [ "$(id -u)" -eq 0 ]; then
        mknod "$work/myfull" c 1 7
        expect 1 "exists and is not a regular file (a special file)" \
            "$cornell" -o "$out/x.exr" --report "$work/myfull" --force "${fast[@]}"
        check "the device node was replaced" test -c "$work/myfull"
    fi
    check "the FIFO was replaced" test -p "$work/fifo.json"
    check "the symlink was replaced" test -L "$work/stdout.json"
    no_outputs
    ;;
10)  # Values that overflow float are errors naming the field.
    expect 1 "light 0 intensity 1e+300 does not fit in a float" --info "$(gen light_1e300)"
    expect 1 "emissiveStrength" --info "$(gen emissive_1_1e300)"
    expect 1 "emissiveFactor x emissiveStrength" --info "$(gen emissive_1e38_17)"
    expect 2 "--env: 'NaN' is not a finite number" "$cornell" -o "$out/x.exr" --env NaN,1,1
    expect 2 "--env: '1e39' is not a finite number that fits a float" "$cornell" -o "$out/x.exr" --env 1e39,1,1
    expect 2 "--time-limit: 'NaN' is not a finite number" "$cornell" -o "$out/x.exr" --time-limit NaN
    no_outputs
    ;;
11)  # A degenerate camera transform is an error naming the node.
    for kind in scale0 rotation0 matrix0 far; do
        expect 1 "node 8: " "$(gen camera_$kind)" -o "$out/$kind.exr" "${fast[@]}"
        check "$kind: $(cat "$work/err")" grep -Eq "degenerate|not a unit quaternion" "$work/err"
    done
    no_outputs
    ;;
12)  # The camera's aspect ratio cannot bypass the size cap.
    expect 2 "aspectRatio gives a 400 x 40000 image" "$(gen aspect_0.01)" -o "$out/x.exr" --width 400 --spp 1
    expect 2 "the height must be 1 to 32768" "$(gen aspect_1e-300)" -o "$out/x.exr" --width 400 --spp 1
    expect 2 "aspectRatio gives a 400 x 0 image" "$(gen aspect_1e300)" -o "$out/x.exr" --width 400 --spp 1
    expect 1 "cameras[0].perspective.aspectRatio 0.0 must be > 0" "$(gen aspect_0)" -o "$out/x.exr" --width 400 --spp 1
    no_outputs
    ;;
13)  # Messages: name the file or option, one short printable line.
    expect 1 "mesh.bin : is a directory" --info "$(gen buffer_dir)"
    expect 0 "tex.png : is a directory" --info "$(gen image_dir)"
    f=$(gen truncated_data_uri)
    expect 1 "truncated.gltf: invalid JSON" --info "$f"
    check "message of $(wc -c <"$work/err") bytes" test "$(wc -c <"$work/err")" -lt 300
    expect 1 'not_json.gltf: invalid JSON' --info "$(gen png_as_gltf)"
    check "raw bytes in the message: $(od -c "$work/err" | head -3)" test -z "$(LC_ALL=C grep -P '[^\x20-\x7e\n]' "$work/err")"
    check "the 0x89 byte is not escaped" grep -qF '\x89' "$work/err"
    expect 1 "buffers[0].uri '/etc/passwd': absolute paths are refused" --info "$(gen absolute_uri)"
    expect 1 "accessors[0].sparse.count 2147483648 is outside [1, 2147483647]" --info "$(gen sparse_2_31)"
    expect 2 "--spp: 'abc' is not a whole number" "$cornell" --spp abc
    expect 1 "the merged 30000 x 30000 image (the display window of $work/claims.exr)" merge "$(gen exr_claims_30000)" -o "$out/m.exr"
    expect 1 "cornell-box.gltf: --camera 5: camera 5 out of range" "$cornell" -o "$out/x.exr" --camera 5
    expect 1 "cornell-box.gltf: --camera 5" --info "$cornell" --camera 5
    no_outputs
    ;;
14)  # --threads beyond the hardware: one line, and the summary reports the threads used.
    hw=$(nproc)
    expect 0 "--threads 1024: this machine has $hw hardware threads; using $hw" "$cornell" -o "$out/x.exr" "${fast[@]}" --threads 1024
    check "summary: $(cat "$work/err")" grep -q "$hw threads" "$work/err"
    check "more than two lines on stderr: $(cat "$work/err")" test "$(wc -l <"$work/err")" -eq 2
    rm -f "$out"/*
    ;;
15)  # GLB version 1 is refused; version 2 of the same content loads.
    expect 1 "GLB version 1: glTF 2.0 requires GLB version 2" --info "$(gen glb_v1)"
    expect 0 "triangles" --info "$(gen glb_v2)"
    ;;
16)  # --env FILE: a bad map is one line naming the file and the reason, exit 1,
    # nothing written; sizes are refused from the header; R,G,B keeps its checks.
    env() { expect "$1" "$2" "$cornell" -o "$out/x.exr" "${fast[@]}" --env "${@:3}"; }
    env 1 "nan.exr: texel (5, 2) G is nan: an environment map holds radiance" "$(gen env_nan)"
    env 1 "negative.exr: texel (5, 2) G is -0.5" "$(gen env_negative)"
    env 1 "inf.exr: texel (5, 2) G is inf" "$(gen env_inf)"
    env 1 "truncated.exr: cannot read as OpenEXR" "$(gen env_truncated_exr)"
    env 1 "text.exr: not an environment map: neither OpenEXR nor Radiance HDR" "$(gen env_text)"
    env 1 "claims.exr (30000 x 30000 texels) needs an estimated 23 GiB" "$(gen env_claims_exr)" --max-memory 1G
    env 1 "claims.hdr (30000 x 30000 texels) needs an estimated 23 GiB" "$(gen env_claims_hdr)" --max-memory 1G
    env 1 "$work/missing.exr: cannot open the file: No such file or directory" "$work/missing.exr"
    env 1 "$work: is a directory" "$work"
    env 1 "/dev/zero: is not a regular file (it is a character device)" /dev/zero
    check "a line per failure: $(cat "$work/err")" test "$(wc -l <"$work/err")" -eq 1
    env 2 "--env: '1,2' is neither R,G,B (three numbers) nor an existing environment map file" 1,2
    env 2 "--env-rotate: 'nan' is not a finite angle" 1,1,1 --env-rotate nan
    env 2 "--env-scale: '-1' must be >= 0" 1,1,1 --env-scale -1
    good=$(gen env_good_exr)
    expect 1 "--output $good: the same file as the input $good" "$cornell" -o "$good" --force "${fast[@]}" --env "$good"
    no_outputs
    env 0 "environment 8x4" "$good" --env-rotate 30 --env-scale 2
    # Parts of a split render must use the same map, turned and scaled the same way.
    part=(--width 16 --height 12 --spp 1 --env "$good")
    expect 0 "wrote" "$cornell" -o "$work/q1.exr" --crop 0,0,16,6 "${part[@]}"
    expect 0 "wrote" "$cornell" -o "$work/q2.exr" --crop 0,6,16,12 "${part[@]}" --env-rotate 10
    expect 1 "rotate 0x1.4p+3 differs from $work/q1.exr's map" merge "$work/q1.exr" "$work/q2.exr" -o "$out/m.exr"
    env 0 "environment 8x4" "$(gen env_good_hdr)" -f
    env 0 "wrote" 0.5,0.5,0.5 -f
    rm -f "$out"/*
    ;;
*)
    fail "unknown item $item"
    ;;
esac
finish
