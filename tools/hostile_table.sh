#!/usr/bin/env bash
# Runs each case of docs/reliability.md's table once and prints "case | rc | first
# stderr line" (paths shortened): the source of the table's rc and message columns.
# Usage: tools/hostile_table.sh build/ci/app/tripla
root=$(cd "$(dirname "$0")/.." && pwd); T=$(realpath "$1"); S=$root/scenes; G="python3 $root/tests/app/hostile_gen.py"; W=$(mktemp -d); cd $W
C=$S/cornell-box.gltf
run() { local name=$1; shift; "$@" >/dev/null 2>err; rc=$?; printf '%s | %s | %s\n' "$name" "$rc" "$(grep -v '^$' err | head -1 | sed "s|$W/||g; s|$S/||g")"; rm -f out.d/* 2>/dev/null; }
mkdir out.d
g() { $G "$1" $C $W; }
run 1 $T --info $(g nested_json)
run 2a $T --info /dev/zero
mkfifo fifo.gltf; run 2b timeout 20 $T --info fifo.gltf
run 2c $T --info $(g buffer_dev_zero)
run 3 $T $(g unused_image_dev_zero) -o out.d/x.exr --spp 1 --width 16
run 4a $T --info $(g four_textures) --max-memory 100M
run 4a2 $T --info $W/four_textures.gltf --max-memory 200M
run 4b $T --info $(g huge_count) --max-memory 1G
run 4c $T $(g instanced) -o out.d/i.exr
run 4d $T merge $(g exr_claims_30000) -o out.d/m.exr
run 4e $T merge $W/claims.exr -o out.d/m.exr --max-memory 100G
$T $C -o out.d/s.exr --spp 1000000 --width 64 2>err & p=$!; sleep 1; kill -INT $p; wait $p; echo "5a INT | $? | $(head -2 err | tr -d '\n')"
$T $C -o out.d/s.exr --spp 1000000 --width 64 2>err & p=$!; sleep 1; kill -TERM $p; wait $p; echo "5b TERM | $? | $(head -2 err | tr -d '\n')"
(ulimit -f 4; $T $C -o out.d/u.exr --spp 1 --width 64 2>err); echo "5c ulimit | $? | $(head -1 err | sed "s|$W/||g")"; ls -A out.d
run 6a $T $C -o out.d/x.exr --preview out.d/x.exr --force
run 6b $T $C -o out.d/x.exr --report out.d/x.exr
$T $C -o p1.exr --crop 0,0,16,6 --width 16 --height 12 --spp 1 2>/dev/null; $T $C -o p2.exr --crop 0,6,16,12 --width 16 --height 12 --spp 1 2>/dev/null
run 6c $T merge p1.exr p2.exr -o out.d/g.exr --report out.d/g.exr
run 6d $T merge p1.exr p2.exr -o out.d/g.exr --report p2.exr --force
run 7a $T $C -o out.d/x.exr --preview out.d/p.txt
run 7b $T $C -o out.d/x.exr --report /proc/x.json
mkdir d.exr r.json
run 7c $T $C -o d.exr --force
run 7d $T $C -o out.d/x.exr --report r.json --force
(ulimit -f 8; $T $C -o out.d/a.exr --preview out.d/p.png --spp 1 --width 128 2>err); echo "8 | $? | $(head -1 err | sed "s|$W/||g")"; ls -A out.d
mknod myfull c 1 7; run 9a $T $C -o out.d/x.exr --report myfull --force --spp 1 --width 16
ln -s /proc/self/fd/1 so.json; run 9b $T $C -o out.d/x.exr --report so.json --force --spp 1 --width 16
run 10a $T --info $(g light_1e300)
run 10b $T --info $(g emissive_1_1e300)
run 10c $T --info $(g emissive_1e38_17)
run 10d $T $C --env NaN,1,1
run 10e $T $C --env 1e39,1,1
run 10f $T $C --time-limit NaN
for k in scale0 rotation0 matrix0 far; do run 11-$k $T $(g camera_$k) -o out.d/x.exr --spp 1 --width 16; done
run 12a $T $(g aspect_0.01) -o out.d/x.exr --width 400
run 12b $T $(g aspect_1e-300) -o out.d/x.exr --width 400
run 12c $T $(g aspect_1e300) -o out.d/x.exr --width 400
run 12d $T $(g aspect_0) -o out.d/x.exr --width 400
mkdir d13a d13b
run 13a $T --info $($G buffer_dir $C $W/d13a)
run 13b $T --info $($G image_dir $C $W/d13b)
run 13c $T --info $(g truncated_data_uri); echo "   (message bytes: $(wc -c < err))"
run 13d $T --info $(g png_as_gltf)
run 13e $T --info $(g absolute_uri)
run 13f $T --info $(g sparse_2_31)
run 13g $T $C --spp abc
run 13h $T $C -o out.d/x.exr --camera 5
run 14 $T $C -o out.d/x.exr --spp 1 --width 16 --threads 8
$T $C -o out.d/y.exr --spp 1 --width 16 --threads 8 2>&1 | tail -1
run 15 $T --info $(g glb_v1)
rm -rf $W
