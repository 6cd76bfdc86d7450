#!/usr/bin/env python3
"""Generators of the memory group's hostile inputs (tests/hostile/memory_test.sh): small
files that claim, or make a loader build, far more memory than --max-memory allows.

Usage: memory_gen.py CASE CORNELL_BOX_GLTF OUT_DIR
Writes OUT_DIR/<CASE>.<ext> and prints its path.
"""
import base64
import json
import os
import struct
import sys


def attr(name, kind, data, claim=None):
    """One OpenEXR header attribute; `claim` puts another size before the value."""
    size = len(data) if claim is None else claim
    return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", size) + data


def varint(n):
    """Draco's varUI32: 7 bits a byte, least significant first, the top bit for 'more'."""
    out = b""
    while True:
        b = n & 0x7F
        n >>= 7
        out += bytes([b | (0x80 if n else 0)])
        if not n:
            return out


def exr_image(width, height, extra=b"", tripla_part=False):
    """An uncompressed float32 scanline OpenEXR file (channels B, G, R, all 0.5) with the
    attributes `extra` appended to its header. OpenEXR 2 spec, 'The OpenEXR File Layout'."""
    chlist = b"".join(c.encode() + b"\0" + struct.pack("<iBBBBii", 2, 0, 0, 0, 0, 1, 1) for c in "BGR") + b"\0"
    box = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    header = (attr("channels", "chlist", chlist) + attr("compression", "compression", b"\x00") +
              attr("dataWindow", "box2i", box) + attr("displayWindow", "box2i", box) +
              attr("lineOrder", "lineOrder", b"\x00") + attr("pixelAspectRatio", "float", struct.pack("<f", 1)) +
              attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0)) +
              attr("screenWindowWidth", "float", struct.pack("<f", 1)) + extra + b"\0")
    line_bytes = 3 * 4 * width
    start = 8 + len(header) + 8 * height
    offsets = b"".join(struct.pack("<Q", start + y * (8 + line_bytes)) for y in range(height))
    lines = b"".join(struct.pack("<ii", y, line_bytes) + struct.pack("<f", 0.5) * (3 * width) for y in range(height))
    return b"\x76\x2f\x31\x01" + struct.pack("<I", 2) + header + offsets + lines


def main():
    case, source, out = sys.argv[1], sys.argv[2], sys.argv[3]
    with open(source) as f:
        doc = json.load(f)
    if case == "exr_string_claims_2g":
        # A 16 x 4 image whose `comment` string claims 2^31 - 1 bytes, the file a few hundred.
        path = os.path.join(out, "claims_2g.exr")
        data = exr_image(16, 4, attr("comment", "string", b"", claim=2**31 - 1))
        with open(path, "wb") as f:
            f.write(data)
    elif case == "exr_string_holds_150m":
        # A string attribute that really holds 150 MiB (a sparse file): it fits in the file
        # but not in a 100 MiB budget.
        path = os.path.join(out, "holds_150m.exr")
        size = 150 << 20
        head = exr_image(16, 4, attr("comment", "string", b"", claim=size))
        # exr_image put the claim's (empty) value before the header's end: rebuild with the
        # value's bytes as a hole, the rest of the file after it.
        cut = head.index(b"comment\0string\0") + len(b"comment\0string\0") + 4
        with open(path, "wb") as f:
            f.write(head[:cut])
            f.seek(size, os.SEEK_CUR)
            f.write(head[cut:])
    elif case.startswith("json_zeros_"):
        # json_zeros_N: N zeros in the root's extras (10^7: 20 MB of JSON).
        n = int(case[len("json_zeros_"):])
        path = os.path.join(out, "zeros_%d.gltf" % n)
        text = json.dumps(doc)
        assert text.endswith("}")
        with open(path, "w") as f:
            f.write(text[:-1] + ', "extras": [' + "0," * (n - 1) + "0]}")
    elif case.startswith("nodes_"):
        # nodes_N: N nodes drawing the (not emitting) floor mesh, all in the scene's list.
        n = int(case[len("nodes_"):])
        path = os.path.join(out, "nodes_%d.gltf" % n)
        doc["nodes"] = []
        doc.pop("cameras", None)
        doc["scenes"] = [{"nodes": []}]
        text = json.dumps(doc)
        nodes = ",".join('{"mesh":0}' for _ in range(n))
        scene_nodes = ",".join(str(i) for i in range(n))
        # The scene's list first: it comes before the root's "nodes" in the text.
        text = text.replace('"scenes": [{"nodes": []}]', '"scenes": [{"nodes": [' + scene_nodes + "]}]", 1)
        text = text.replace('"nodes": []', '"nodes": [' + nodes + "]", 1)
        with open(path, "w") as f:
            f.write(text)
    elif case.startswith("draco_faces_"):
        # draco_faces_F[_agreeing]: a one-triangle Draco primitive (KHR_draco_mesh_compression)
        # whose 26-byte edgebreaker stream claims F faces (Draco bitstream 2.2: header, then the
        # traversal type, varUI32 encoded vertices and faces, the attribute-data count, varUI32
        # symbols and split symbols; nothing after). libdraco 1.5.5 assigns its corner table,
        # 24 bytes a face, before it finds the stream's end. With _agreeing the accessors claim
        # the same counts (3 F indices), so the glTF's own estimate is what refuses it.
        rest = case[len("draco_faces_"):]
        agreeing = rest.endswith("_agreeing")
        faces = int(rest.split("_")[0])
        stream = b"DRACO" + bytes([2, 2, 1, 1, 0, 0]) + bytes([0]) + varint(3) + varint(faces) + bytes([0])
        stream += varint(faces) + varint(0)
        indices = 3 * faces if agreeing else 3
        gltf = {
            "asset": {"version": "2.0"},
            "extensionsUsed": ["KHR_draco_mesh_compression"],
            "extensionsRequired": ["KHR_draco_mesh_compression"],
            "buffers": [{"byteLength": len(stream),
                         "uri": "data:application/octet-stream;base64," + base64.b64encode(stream).decode()}],
            "bufferViews": [{"buffer": 0, "byteLength": len(stream)}],
            "accessors": [{"componentType": 5126, "count": 3, "type": "VEC3",
                           "min": [0, 0, 0], "max": [1, 1, 0]},
                          {"componentType": 5125, "count": indices, "type": "SCALAR"}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1,
                                        "extensions": {"KHR_draco_mesh_compression": {
                                            "bufferView": 0, "attributes": {"POSITION": 0}}}}]}],
            "nodes": [{"mesh": 0}],
            "scenes": [{"nodes": [0]}],
            "scene": 0,
        }
        path = os.path.join(out, case + ".gltf")
        with open(path, "w") as f:
            json.dump(gltf, f)
    else:
        sys.exit("unknown case " + case)
    print(path)


if __name__ == "__main__":
    main()
