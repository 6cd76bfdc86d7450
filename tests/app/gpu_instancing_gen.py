#!/usr/bin/env python3
"""Scenes for tests/app/gpu_instancing_test.sh, written into OUT_DIR (not committed).

    gpu_instancing_gen.py KIND OUT_DIR   -> prints the path of the scene written

KIND:
  gpu_N        a 12-triangle box drawn N times by one node's EXT_mesh_gpu_instancing
               (TRANSLATION on a grid, ROTATION about tilted axes, SCALE non-uniform; float),
               under a rotated, translated parent
  nodes_N      the same N instances as one child node each (translation, rotation and scale
               written as the float values' doubles, so the two files hold the same numbers)
  webp_required  a textured square whose texture exists only as EXT_texture_webp (required)
"""
import base64
import json
import math
import os
import struct
import sys

BOX_POSITIONS = [(x, y, z) for x in (-0.4, 0.4) for y in (0.0, 0.8) for z in (-0.4, 0.4)]
BOX_INDICES = [0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
               2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5]
PARENT = {"translation": [0.25, -0.5, 0.0], "rotation": [0.0, 0.19866933, 0.0, 0.98006658]}


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def instances(n):
    side = max(1, math.ceil(n ** (1 / 3)))
    out = []
    for i in range(n):
        gx, gy, gz = i % side, (i // side) % side, i // (side * side)
        a = 0.37 * i
        ax = (1.0, 0.5, 0.25)
        norm = math.sqrt(sum(c * c for c in ax))
        s = math.sin(a / 2) / norm
        t = [f32(1.1 * gx), f32(1.1 * gy), f32(-1.1 * gz)]
        r = [f32(ax[0] * s), f32(ax[1] * s), f32(ax[2] * s), f32(math.cos(a / 2))]
        sc = [f32(0.6 + 0.05 * (i % 7)), f32(0.8 if i % 5 else -0.8), f32(0.7)]
        out.append((t, r, sc))
    return out


def box_buffer():
    pos = b"".join(struct.pack("<3f", *p) for p in BOX_POSITIONS)
    idx = struct.pack("<%dH" % len(BOX_INDICES), *BOX_INDICES)
    return pos, idx


def base_doc():
    return {
        "asset": {"version": "2.0", "generator": "tests/app/gpu_instancing_gen.py"},
        "scene": 0,
        "scenes": [{"nodes": []}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.6, 0.4, 1], "roughnessFactor": 0.5}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3",
             "min": [-0.4, 0.0, -0.4], "max": [0.4, 0.8, 0.4]},
            {"bufferView": 1, "componentType": 5123, "count": 36, "type": "SCALAR"},
        ],
        "bufferViews": [],
        "buffers": [],
    }


def write(doc, blob, out_dir, name):
    bin_name = name + ".bin"
    with open(os.path.join(out_dir, bin_name), "wb") as f:
        f.write(blob)
    doc["buffers"] = [{"byteLength": len(blob), "uri": bin_name}]
    path = os.path.join(out_dir, name + ".gltf")
    with open(path, "w") as f:
        json.dump(doc, f, separators=(",", ":"))
    return path


def gpu(n, out_dir):
    doc = base_doc()
    pos, idx = box_buffer()
    inst = instances(n)
    parts = [pos, idx,
             b"".join(struct.pack("<3f", *t) for t, _, _ in inst),
             b"".join(struct.pack("<4f", *r) for _, r, _ in inst),
             b"".join(struct.pack("<3f", *s) for _, _, s in inst)]
    blob = b""
    for p in parts:
        doc["bufferViews"].append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(p)})
        blob += p + b"\0" * (-len(p) % 4)
    for view, kind in ((2, "VEC3"), (3, "VEC4"), (4, "VEC3")):
        doc["accessors"].append({"bufferView": view, "componentType": 5126, "count": n, "type": kind})
    doc["nodes"] = [
        {"mesh": 0, "extensions": {"EXT_mesh_gpu_instancing": {
            "attributes": {"TRANSLATION": 2, "ROTATION": 3, "SCALE": 4}}}},
        dict(PARENT, children=[0]),
    ]
    doc["scenes"][0]["nodes"] = [1]
    doc["extensionsUsed"] = ["EXT_mesh_gpu_instancing"]
    doc["extensionsRequired"] = ["EXT_mesh_gpu_instancing"]
    return write(doc, blob, out_dir, "gpu_%d" % n)


def nodes(n, out_dir):
    doc = base_doc()
    pos, idx = box_buffer()
    blob = pos + idx
    doc["bufferViews"] = [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos)},
                          {"buffer": 0, "byteOffset": len(pos), "byteLength": len(idx)}]
    doc["nodes"] = [{"mesh": 0, "translation": t, "rotation": r, "scale": s} for t, r, s in instances(n)]
    doc["nodes"].append(dict(PARENT, children=list(range(n))))
    doc["scenes"][0]["nodes"] = [n]
    return write(doc, blob, out_dir, "nodes_%d" % n)


def webp_required(out_dir):
    # A 4 x 4 blue WebP (lossy VP8), written by OpenImageIO's oiiotool.
    webp = bytes.fromhex(
        "52494646420000005745425056503820360000001002009d012a0400040000000025a00274ba01f801fa00"
        "03c800feffdaa505fffc4f4e6f1153cafff89e9fff0e3ea30a0ffc2fe00000")
    uri = "data:image/webp;base64," + base64.b64encode(webp).decode()
    doc = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
        "textures": [{"extensions": {"EXT_texture_webp": {"source": 0}}}],
        "images": [{"uri": uri}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]},
                      {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 24}],
        "extensionsUsed": ["EXT_texture_webp"], "extensionsRequired": ["EXT_texture_webp"],
    }
    blob = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack("<6f", 0, 0, 1, 0, 0, 1)
    return write(doc, blob, out_dir, "webp_required")


def main():
    kind, out_dir = sys.argv[1], sys.argv[2]
    if kind.startswith("gpu_"):
        print(gpu(int(kind[4:]), out_dir))
    elif kind.startswith("nodes_"):
        print(nodes(int(kind[6:]), out_dir))
    elif kind == "webp_required":
        print(webp_required(out_dir))
    else:
        sys.exit("unknown kind " + kind)


if __name__ == "__main__":
    main()
