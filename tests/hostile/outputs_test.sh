#!/usr/bin/env bash
# Outputs under faults (third hostile pass, group "outputs"): a failed --force commit keeps
# the old files (02), kill -9 at every step of a commit leaves the old set, the new set or
# hidden leftovers that the next run settles (03), leftovers without O_TMPFILE are removed
# by the next run and by merge (04), non-UTF-8 paths in the JSON reports (16), and names too
# long for the file system refused before any work (17). Faults come from an LD_PRELOAD shim
# built here from outputs_shim.c.
# Usage: outputs_test.sh ITEM TRIPLA SCENES_DIR
set -u
item=$1
tripla=$2
scenes=$3
here=$(dirname "$0")
. "$here/../app/check_lib.sh"
hang=${TRIPLA_TEST_HANG_SECONDS:-60}
expect() {
    local want=$1 text=$2; shift 2
    expect_run "$want" "$text" timeout "$hang" "$tripla" "$@"
}
cornell=$scenes/cornell-box.gltf
fast=(--spp 1 --width 16)
out=$work/out.d
mkdir "$out"
no_outputs() { check "files left in $out: $(ls -A "$out")" test -z "$(ls -A "$out")"; }
shim=$work/shim.so
build_shim() {
    cc -shared -fPIC -O1 -o "$shim" "$here/outputs_shim.c" -ldl || { echo "FAIL: cannot build the shim"; exit 1; }
}
# Runs a command with the shim and the faults given as VAR=VALUE before it.
faulty() { timeout -s KILL "$hang" env LD_PRELOAD="$shim" "$@"; }
hidden() { ls -A "$1" | grep -E '^\..*\.tripla-' | tr '\n' ' '; }
is_old() { printf 'OLD %s\n' "$1" | cmp -s - "$1"; }
make_old() { local f; for f in "$@"; do echo "OLD $f" >"$f"; done; }
# The outputs' state: "old" (every file is the one from before), "new" (every file exists and
# none is from before), "none" (no file), else "mixed".
set_state() {
    local f olds=0 news=0
    for f in "$@"; do
        if [ ! -e "$f" ]; then :; elif is_old "$f"; then olds=$((olds + 1)); else news=$((news + 1)); fi
    done
    if [ $olds -eq $# ]; then echo old; elif [ $news -eq $# ]; then echo new
    elif [ $((olds + news)) -eq 0 ]; then echo none; else echo mixed; fi
}
# Two crop parts of one render, for merge.
make_parts() {
    "$tripla" "$cornell" -o "$work/p1.exr" --crop 0,0,16,6 --width 16 --height 12 --spp 1 2>/dev/null
    "$tripla" "$cornell" -o "$work/p2.exr" --crop 0,6,16,12 --width 16 --height 12 --spp 1 2>/dev/null
}

# Kill tripla (COMMAND... with the outputs OUTS) just before each rename, link or unlink in
# turn, until a run finishes. After each kill: the visible outputs are the old set, the new
# set, or (only with a journal beside them) a mix; then the next run on the same outputs,
# without --force, settles it: no hidden name left, and the set is whole, old or new.
# Usage: kill_sweep LABEL OLD(yes/no) "OUTS" COMMAND...
kill_sweep() {
    local label=$1 old=$2 outs=$3; shift 3
    local n rc state left next
    for n in $(seq 1 80); do
        rm -rf "$out" && mkdir "$out"
        [ "$old" = yes ] && make_old $outs
        faulty TRIPLA_SHIM_KILL_AT=$n "$@" --force >"$work/log" 2>&1
        rc=$?
        state=$(set_state $outs)
        left=$(hidden "$out")
        if [ $rc -ne 137 ]; then
            check "$label: the run without a kill: exit $rc, state $state, left '$left': $(cat "$work/log")" \
                test $rc -eq 0 -a "$state" = new -a -z "$left"
            check "$label: only $n kill moments" test $n -gt 5
            return
        fi
        case $state in
        old | new | none) ;;
        *) check "$label, kill $n: outputs $state without a journal beside them (left: '$left')" \
               grep -q '\.commit ' <<<"$left " ;;
        esac
        [ "$old" = no ] && [ "$state" = old ] && fail "$label, kill $n: state old without old files"
        # The next run on the same outputs settles what the kill left.
        "$@" >"$work/next" 2>&1
        next=$?
        state=$(set_state $outs)
        left=$(hidden "$out")
        check "$label, kill $n: the next run left '$left': $(cat "$work/next")" test -z "$left"
        if [ "$old" = yes ]; then
            check "$label, kill $n: after the next run the outputs are $state: $(cat "$work/next")" \
                test "$state" = old -o "$state" = new
        else
            check "$label, kill $n: after the next run (exit $next) the outputs are $state: $(cat "$work/next")" \
                test "$state" = new
        fi
    done
    fail "$label: still killed after 80 steps"
}

case $item in
02)  # A failed --force commit: the old outputs stay, every one of them.
    build_shim
    outs="$out/x.exr $out/x.png $out/x.json"
    for n in 1 2 3; do
        make_old $outs
        faulty TRIPLA_SHIM_FAIL_PLACE=$n "$tripla" "$cornell" -o "$out/x.exr" --preview "$out/x.png" --report "$out/x.json" \
            --force "${fast[@]}" >"$work/log" 2>&1
        rc=$?
        check "rename $n fails: exit $rc, want 1: $(cat "$work/log")" test $rc -eq 1
        check "rename $n fails: message: $(cat "$work/log")" grep -q "cannot rename the temporary file into place: Input/output error" "$work/log"
        [ $n -gt 1 ] && check "rename $n fails: put back: $(cat "$work/log")" grep -q "the outputs already replaced were put back" "$work/log"
        check "rename $n fails: reported as written: $(cat "$work/log")" test -z "$(grep wrote "$work/log")"
        check "rename $n fails: outputs $(set_state $outs), want old" test "$(set_state $outs)" = old
        check "rename $n fails: left $(hidden "$out")" test -z "$(hidden "$out")"
    done
    # Without hard links the old files cannot be kept: a file replaced before the failure
    # stays replaced, and the message names it.
    make_old $outs
    faulty TRIPLA_SHIM_NO_HARDLINK=1 TRIPLA_SHIM_FAIL_PLACE=2 "$tripla" "$cornell" -o "$out/x.exr" --preview "$out/x.png" \
        --report "$out/x.json" --force "${fast[@]}" >"$work/log" 2>&1
    check "no hard links: exit $?: $(cat "$work/log")" \
        grep -q "x.png: cannot rename the temporary file into place: Input/output error; already replaced and not put back, since their file system made no second name for the old file: $out/x.exr" "$work/log"
    check "no hard links: the others stay old" is_old "$out/x.png"
    check "no hard links: the others stay old" is_old "$out/x.json"
    check "no hard links: left $(hidden "$out")" test -z "$(hidden "$out")"
    # Without old files and without --force: the link of the second fails, none remains.
    rm -f "$out"/*
    faulty TRIPLA_SHIM_FAIL_PLACE=2 "$tripla" "$cornell" -o "$out/x.exr" --report "$out/x.json" "${fast[@]}" >"$work/log" 2>&1
    check "new outputs, link 2 fails: exit $?: $(cat "$work/log")" grep -q "x.json: cannot create: Input/output error" "$work/log"
    no_outputs
    # merge likewise.
    make_parts
    make_old "$out/g.exr" "$out/g.json"
    faulty TRIPLA_SHIM_FAIL_PLACE=2 "$tripla" merge "$work/p1.exr" "$work/p2.exr" -o "$out/g.exr" --report "$out/g.json" --force \
        >"$work/log" 2>&1
    rc=$?
    check "merge, rename 2 fails: exit $rc: $(cat "$work/log")" test $rc -eq 1
    check "merge, rename 2 fails: outputs $(set_state "$out/g.exr" "$out/g.json")" test "$(set_state "$out/g.exr" "$out/g.json")" = old
    check "merge, rename 2 fails: left $(hidden "$out")" test -z "$(hidden "$out")"
    # No fault: all replaced.
    faulty TRIPLA_SHIM_FAIL_PLACE=0 "$tripla" merge "$work/p1.exr" "$work/p2.exr" -o "$out/g.exr" --report "$out/g.json" --force \
        >"$work/log" 2>&1
    check "merge without a fault: $(cat "$work/log")" test "$(set_state "$out/g.exr" "$out/g.json")" = new
    ;;
03)  # kill -9 at every step of a commit, for render and merge, with and without old files.
    build_shim
    kill_sweep "render over old files" yes "$out/x.exr $out/x.json" \
        "$tripla" "$cornell" -o "$out/x.exr" --report "$out/x.json" "${fast[@]}"
    kill_sweep "render, new files" no "$out/x.exr $out/x.json" \
        "$tripla" "$cornell" -o "$out/x.exr" --report "$out/x.json" "${fast[@]}"
    make_parts
    kill_sweep "merge over old files" yes "$out/g.exr $out/g.json" \
        "$tripla" merge "$work/p1.exr" "$work/p2.exr" -o "$out/g.exr" --report "$out/g.json"
    kill_sweep "merge, new files" no "$out/g.exr $out/g.json" \
        "$tripla" merge "$work/p1.exr" "$work/p2.exr" -o "$out/g.exr" --report "$out/g.json"
    # A settled run with the outputs in two directories: the journal beside each output.
    mkdir -p "$work/other"
    make_old "$out/x.exr" "$work/other/x.json"
    faulty TRIPLA_SHIM_KILL_AT=10 "$tripla" "$cornell" -o "$out/x.exr" --report "$work/other/x.json" --force "${fast[@]}" \
        >/dev/null 2>&1
    "$tripla" "$cornell" -o "$out/x.exr" --report "$work/other/x.json" "${fast[@]}" >"$work/next" 2>&1
    state=$(set_state "$out/x.exr" "$work/other/x.json")
    check "two directories: $state, left '$(hidden "$out")$(hidden "$work/other")': $(cat "$work/next")" \
        test "$state" != mixed -a -z "$(hidden "$out")$(hidden "$work/other")"
    # Kills at moments spread over a longer render (about 2 s on the 2-core build machine;
    # the commit is a small part of it), with AOVs, a report and a preview.
    outs="$out/k.exr $out/k.json $out/k.png"
    for delay in 0.3 0.6 0.9 1.2 1.5 1.8; do
        rm -rf "$out" && mkdir "$out"
        make_old $outs
        "$tripla" "$cornell" -o "$out/k.exr" --report "$out/k.json" --preview "$out/k.png" --force --spp 1 \
            --width 768 --height 768 --aov albedo,normal,depth 2>/dev/null &
        pid=$!
        sleep $delay
        kill -KILL $pid 2>/dev/null
        wait $pid 2>/dev/null
        state=$(set_state $outs)
        left=$(hidden "$out")
        [ "$state" = mixed ] && check "kill after ${delay}s: mixed outputs without a journal ($left)" grep -q '\.commit ' <<<"$left "
        "$tripla" "$cornell" -o "$out/k.exr" --report "$out/k.json" --preview "$out/k.png" --spp 1 --width 16 \
            >"$work/next" 2>&1
        state=$(set_state $outs)
        check "kill after ${delay}s: then $state, left '$(hidden "$out")'" test "$state" != mixed -a -z "$(hidden "$out")"
    done
    ;;
04)  # Without O_TMPFILE, kill -9 leaves a hidden named temporary; the next run removes it.
    build_shim
    faulty TRIPLA_SHIM_NO_TMPFILE=1 "$tripla" "$cornell" -o "$out/x.exr" --report "$out/x.json" "${fast[@]}" >"$work/log" 2>&1
    check "without O_TMPFILE: exit $?: $(cat "$work/log")" test -s "$out/x.exr" -a -s "$out/x.json" -a -z "$(hidden "$out")"
    rm -f "$out"/*
    # Killed while writing the image's temporary.
    faulty TRIPLA_SHIM_NO_TMPFILE=1 TRIPLA_SHIM_KILL_WRITE=1 "$tripla" "$cornell" -o "$out/x.exr" --report "$out/x.json" \
        "${fast[@]}" >/dev/null 2>&1
    left=$(hidden "$out")
    check "killed while writing: a hidden temporary named after its output: '$(ls -A "$out")'" \
        grep -Eq '^\.x\.exr\.tripla-[A-Za-z0-9_]+-[0-9]+-[0-9]+-[0-9]+\.new $' <<<"$left"
    check "killed while writing: no visible output: $(ls "$out")" test -z "$(ls "$out")"
    # Another run's (live) and other files of the same look are never touched.
    tok=$(sed -E 's/^\.x\.exr\.tripla-([A-Za-z0-9_]+)-[0-9]+-[0-9]+-[0-9]+\.new $/\1/' <<<"$left")
    start=$(sed -E 's/^.*\) //' /proc/$$/stat | cut -d' ' -f20)
    keep=(".x.exr.tripla-$tok-$$-$start-0.new" ".x.exr.tripla-otherhost-1-1-0.new" ".y.exr.tripla-$tok-999999-1-0.new"
          ".x.exr.tmp-999999-0.exr" ".x.exr.tripla-$tok-999999-1-0.bak" "x.exr.tripla-$tok-999999-1-0.new")
    for k in "${keep[@]}"; do echo mine >"$out/$k"; done
    expect 0 "tripla: note: removed what tripla process" "$cornell" -o "$out/x.exr" --report "$out/x.json" "${fast[@]}"
    check "the note names the temporary: $(cat "$work/err")" grep -qF "$out/${left% }" "$work/err"
    check "a file of another host is named: $(cat "$work/err")" grep -q "otherhost-1-1-0.new: left by tripla process 1 on otherhost, which cannot be checked from this host; not touched" "$work/err"
    check "the temporary is still there" test ! -e "$out/${left% }"
    for k in "${keep[@]}"; do check "$k was removed" test -e "$out/$k"; done
    rm -f "$out"/* "$out"/.[!.]*
    # merge removes its outputs' leftovers too.
    make_parts
    faulty TRIPLA_SHIM_NO_TMPFILE=1 TRIPLA_SHIM_KILL_WRITE=1 "$tripla" merge "$work/p1.exr" "$work/p2.exr" -o "$out/g.exr" \
        --report "$out/g.json" >/dev/null 2>&1
    check "merge killed while writing: a hidden temporary: '$(ls -A "$out")'" test -n "$(hidden "$out")"
    expect 0 "tripla: note: removed what tripla process" merge "$work/p1.exr" "$work/p2.exr" -o "$out/g.exr" --report "$out/g.json"
    check "merge: left '$(hidden "$out")'" test -z "$(hidden "$out")"
    # And a render killed without O_TMPFILE is cleaned up by a merge onto the same outputs.
    rm -f "$out"/*
    faulty TRIPLA_SHIM_NO_TMPFILE=1 TRIPLA_SHIM_KILL_WRITE=1 "$tripla" "$cornell" -o "$out/g.exr" "${fast[@]}" >/dev/null 2>&1
    check "render killed: a hidden temporary: '$(ls -A "$out")'" test -n "$(hidden "$out")"
    expect 0 "tripla: note: removed what tripla process" merge "$work/p1.exr" "$work/p2.exr" -o "$out/g.exr"
    check "merge after a killed render: left '$(hidden "$out")'" test -z "$(hidden "$out")"
    ;;
16)  # Paths that are not UTF-8 reach the JSON reports losslessly, and the run succeeds.
    bad=$'\xff'
    mkdir "$work/sc${bad}nes"
    cp "$cornell" "$work/sc${bad}nes/b${bad}x.gltf"
    scene="$work/sc${bad}nes/b${bad}x.gltf"
    expect 0 "wrote" "$scene" -o "$out/fr${bad}me.exr" --report "$out/r${bad}.json" "${fast[@]}"
    check "report of the render: $(cat "$work/err")" python3 - "$out/r${bad}.json" "$out/fr${bad}me.exr" "$scene" <<'EOF'
import json, os, sys
report, output, scene = (os.fsencode(a) for a in sys.argv[1:])
with open(report, "rb") as f:
    j = json.loads(f.read().decode("utf-8"))
assert bytes.fromhex(j["output_hex"]) == output, j
assert bytes.fromhex(j["scene_hex"]) == scene, j
assert "\ufffd" in j["output"] and "\ufffd" in j["scene"], j
EOF
    # merge: parts with such names.
    "$tripla" "$scene" -o "$work/p${bad}1.exr" --crop 0,0,16,6 --width 16 --height 12 --spp 1 2>/dev/null
    "$tripla" "$scene" -o "$work/p${bad}2.exr" --crop 0,6,16,12 --width 16 --height 12 --spp 1 2>/dev/null
    expect 0 "wrote" merge "$work/p${bad}1.exr" "$work/p${bad}2.exr" -o "$out/g${bad}.exr" --report "$out/g${bad}.json"
    check "report of the merge: $(cat "$work/err")" python3 - "$out/g${bad}.json" "$work/p${bad}1.exr" <<'EOF'
import json, os, sys
report, part = (os.fsencode(a) for a in sys.argv[1:])
with open(report, "rb") as f:
    j = json.loads(f.read().decode("utf-8"))
assert bytes.fromhex(j["parts"][0]["file_hex"]) == part, j
assert "slowest_part_hex" in j, j
EOF
    # Valid UTF-8 that is not ASCII stays as it is, without a _hex twin.
    expect 0 "wrote" "$cornell" -o "$out/é.exr" --report "$out/é.json" "${fast[@]}"
    check "UTF-8 name: $(cat "$out/é.json" | head -3)" python3 -c '
import json, sys; j = json.load(open(sys.argv[1], encoding="utf-8")); assert j["output"].endswith("é.exr") and "output_hex" not in j, j' "$out/é.json"
    ;;
17)  # Names too long for the file system, also once tripla's hidden names are derived from
     # them, are refused before any work.
    slow=(--spp 1000000 --width 64)  # would take minutes if it started rendering
    n250=$(printf 'a%.0s' $(seq 250))
    n300=$(printf 'b%.0s' $(seq 300))
    expect 1 "--report $out/$n250.json: the file name is 255 bytes; tripla first writes it under a hidden name" \
        "$cornell" -o "$out/x.exr" --report "$out/$n250.json" "${slow[@]}"
    check "the longest name that fits is said: $(cat "$work/err")" grep -Eq "use a name of at most [0-9]+ bytes" "$work/err"
    expect 1 "--output $out/$n300.exr: the file name is 304 bytes, over the limit of 255 of its file system (NAME_MAX)" \
        "$cornell" -o "$out/$n300.exr" "${slow[@]}"
    expect 1 "--preview $out/$n250.png: the file name is 254 bytes" "$cornell" -o "$out/x.exr" --preview "$out/$n250.png" --force "${slow[@]}"
    # A path of 4080 bytes fits PATH_MAX (4096) itself, but not with the hidden name beside it.
    deep="$out/$(printf './%.0s' $(seq $(((4080 - ${#out} - 1 - 5) / 2))))"
    expect 1 "(PATH_MAX)" "$cornell" -o "${deep}x.exr" "${slow[@]}"
    make_parts
    expect 1 "merge --output $out/$n250.exr: the file name is 254 bytes" merge "$work/p1.exr" "$work/p2.exr" -o "$out/$n250.exr"
    # A name that fits with its hidden names is fine.
    n150=$(printf 'c%.0s' $(seq 150))
    expect 0 "wrote" "$cornell" -o "$out/$n150.exr" --report "$out/$n150.json" "${fast[@]}"
    rm -f "$out"/*
    no_outputs
    ;;
*)
    echo "unknown item $item"
    exit 2
    ;;
esac
finish
