#!/usr/bin/env python3
"""Generators of the hostile inputs of tests/app/hostile_input_test.sh, each a
few lines from scenes/cornell-box.gltf, so no large file is committed.

Usage: hostile_gen.py CASE CORNELL_BOX_GLTF OUT_DIR
Writes OUT_DIR/<CASE>.<ext> (and any files it refers to) and prints the scene's path.
"""
import base64
import json
import os
import struct
import sys
import zlib


def cornell(path):
    with open(path) as f:
        return json.load(f)


def write_json(doc, out_dir, name):
    path = os.path.join(out_dir, name)
    with open(path, "w") as f:
        json.dump(doc, f)
    return path


def nest(depth):
    """A JSON text of `depth` nested arrays, built as text (json.dumps would recurse)."""
    return "[" * depth + "]" * depth


def png(width, height):
    """A grey 8-bit RGB PNG, compressed by zlib: 2048^2 is about 12 KB."""
    raw = b"".join(b"\x00" + b"\x80" * (3 * width) for _ in range(height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def exr_header_only(width, height, channels):
    """An OpenEXR file whose header claims width x height x channels floats (ZIP, 16 lines
    per chunk) followed by an offset table that points nowhere: a few KB that claim
    gigabytes. OpenEXR 2 spec, 'The OpenEXR File Layout'."""

    def attr(name, kind, data):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(data)) + data

    chlist = b"".join(c.encode() + b"\0" + struct.pack("<iBBBBii", 2, 0, 0, 0, 0, 1, 1) for c in channels) + b"\0"
    box = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    header = (attr("channels", "chlist", chlist) + attr("compression", "compression", b"\x03") +
              attr("dataWindow", "box2i", box) + attr("displayWindow", "box2i", box) +
              attr("lineOrder", "lineOrder", b"\x00") + attr("pixelAspectRatio", "float", struct.pack("<f", 1)) +
              attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0)) +
              attr("screenWindowWidth", "float", struct.pack("<f", 1)) + b"\0")
    chunks = (height + 15) // 16
    start = 8 + len(header) + 8 * chunks
    offsets = b"".join(struct.pack("<Q", start) for _ in range(chunks))
    return b"\x76\x2f\x31\x01" + struct.pack("<I", 2) + header + offsets


def exr_float_image(width, height, texel):
    """An uncompressed float32 OpenEXR scanline file with channels B, G, R (sorted, as the
    format stores them), texel(x, y) -> (r, g, b). OpenEXR 2 spec, 'The OpenEXR File Layout'."""

    def attr(name, kind, data):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(data)) + data

    chlist = b"".join(c.encode() + b"\0" + struct.pack("<iBBBBii", 2, 0, 0, 0, 0, 1, 1) for c in "BGR") + b"\0"
    box = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    header = (attr("channels", "chlist", chlist) + attr("compression", "compression", b"\x00") +
              attr("dataWindow", "box2i", box) + attr("displayWindow", "box2i", box) +
              attr("lineOrder", "lineOrder", b"\x00") + attr("pixelAspectRatio", "float", struct.pack("<f", 1)) +
              attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0)) +
              attr("screenWindowWidth", "float", struct.pack("<f", 1)) + b"\0")
    line_bytes = 3 * 4 * width
    start = 8 + len(header) + 8 * height
    offsets = b"".join(struct.pack("<Q", start + y * (8 + line_bytes)) for y in range(height))
    lines = b""
    for y in range(height):
        values = [texel(x, y) for x in range(width)]
        lines += struct.pack("<ii", y, line_bytes)
        for c in (2, 1, 0):  # B, G, R
            lines += b"".join(struct.pack("<f", v[c]) for v in values)
    return b"\x76\x2f\x31\x01" + struct.pack("<I", 2) + header + offsets + lines


def radiance_hdr(width, height, texel, claim=None):
    """A flat (not run-length encoded) Radiance RGBE file; `claim` = (w, h) puts another
    size in its header than the pixels that follow."""
    import math
    w, h = claim or (width, height)
    out = bytearray(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n" % (h, w))
    for y in range(height):
        for x in range(width):
            rgb = texel(x, y)
            m = max(rgb)
            if m < 1e-32:
                out += b"\0\0\0\0"
                continue
            mantissa, exponent = math.frexp(m)
            scale = mantissa * 256.0 / m
            out += bytes([int(c * scale) for c in rgb] + [exponent + 128])
    return bytes(out)


def glb(doc, version):
    """A GLB with `doc` as its JSON chunk (buffers stay data URIs) and the given version."""
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<I", len(text)) + b"JSON" + text
    return b"glTF" + struct.pack("<II", version, 12 + len(body)) + body


def triangles_buffer(count):
    """`count` small triangles in a row, as float32 positions."""
    out = bytearray()
    for i in range(count):
        x = float(i % 1000)
        y = float(i // 1000)
        out += struct.pack("<9f", x, y, 0, x + 0.5, y, 0, x, y + 0.5, 0)
    return bytes(out)


def main():
    case, source, out = sys.argv[1], sys.argv[2], sys.argv[3]
    d = cornell(source)
    if case == "nested_json":
        # 20,000 levels in `extras` (tinygltf's parse crashed at this depth).
        text = json.dumps(d)
        text = text[:-1] + ', "extras": ' + nest(20000) + "}"
        path = os.path.join(out, "nested.gltf")
        with open(path, "w") as f:
            f.write(text)
        print(path)
    elif case in ("buffer_dev_zero", "buffer_dir"):
        target = "/dev/zero" if case == "buffer_dev_zero" else out
        os.symlink(target, os.path.join(out, "mesh.bin"))
        d["buffers"][0]["uri"] = "mesh.bin"
        print(write_json(d, out, case + ".gltf"))
    elif case in ("unused_image_dev_zero", "image_dir"):
        if case == "unused_image_dev_zero":
            os.symlink("/dev/zero", os.path.join(out, "zero.png"))
            d["images"] = [{"uri": "zero.png"}]
        else:
            os.mkdir(os.path.join(out, "tex.png"))
            d["images"] = [{"uri": "tex.png"}]
            d["textures"] = [{"source": 0}]
            d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
        print(write_json(d, out, case + ".gltf"))
    elif case == "four_textures":
        with open(os.path.join(out, "big.png"), "wb") as f:
            f.write(png(2048, 2048))
        d["images"] = [{"uri": "big.png"}]
        d["textures"] = [{"source": 0} for _ in range(4)]
        # Every material uses a texture; all four textures show the same image.
        for i, m in enumerate(d["materials"]):
            m["pbrMetallicRoughness"]["baseColorTexture"] = {"index": i}
        print(write_json(d, out, "four_textures.gltf"))
    elif case == "huge_count":
        d["accessors"].append({"componentType": 5126, "count": 30000000, "type": "VEC3"})
        d["meshes"][0]["primitives"] = [{"attributes": {"POSITION": len(d["accessors"]) - 1}}]
        print(write_json(d, out, "huge_count.gltf"))
    elif case == "instanced":
        count = 100000
        data = triangles_buffer(count)
        with open(os.path.join(out, "tris.bin"), "wb") as f:
            f.write(data)
        doc = {"asset": {"version": "2.0"}, "scenes": [{"nodes": list(range(5000))}],
               "nodes": [{"mesh": 0, "translation": [0, 0, float(i)]} for i in range(5000)],
               "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
               "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3 * count, "type": "VEC3"}],
               "bufferViews": [{"buffer": 0, "byteLength": len(data)}],
               "buffers": [{"uri": "tris.bin", "byteLength": len(data)}]}
        print(write_json(doc, out, "instanced.gltf"))
    elif case == "exr_claims_30000":
        path = os.path.join(out, "claims.exr")
        with open(path, "wb") as f:
            f.write(exr_header_only(30000, 30000, ["A", "B", "G", "R"]))
        print(path)
    elif case.startswith("light_"):
        d["extensionsUsed"].append("KHR_lights_punctual")
        d.setdefault("extensions", {})["KHR_lights_punctual"] = {
            "lights": [{"type": "point", "intensity": float(case[len("light_"):])}]}
        d["nodes"].append({"translation": [0.278, 0.5, 0.279], "extensions": {"KHR_lights_punctual": {"light": 0}}})
        d["scenes"][0]["nodes"].append(len(d["nodes"]) - 1)
        print(write_json(d, out, case + ".gltf"))
    elif case.startswith("emissive_"):
        # emissive_<factor>_<strength>
        _, factor, strength = case.split("_")
        m = d["materials"][3]
        m["emissiveFactor"] = [float(factor)] * 3
        m["extensions"]["KHR_materials_emissive_strength"]["emissiveStrength"] = float(strength)
        print(write_json(d, out, case + ".gltf"))
    elif case.startswith("camera_"):
        node = d["nodes"][8]
        kind = case[len("camera_"):]
        if kind == "scale0":
            node["scale"] = [0, 0, 0]
        elif kind == "rotation0":
            node["rotation"] = [0, 0, 0, 0]
        elif kind == "matrix0":
            del node["translation"], node["rotation"]
            node["matrix"] = [0.0] * 16
        elif kind == "far":
            node["translation"] = [1e300, 0, 0]
        print(write_json(d, out, case + ".gltf"))
    elif case.startswith("aspect_"):
        d["cameras"][0]["perspective"]["aspectRatio"] = float(case[len("aspect_"):])
        print(write_json(d, out, "aspect.gltf"))
    elif case == "truncated_data_uri":
        d["buffers"].append({"uri": "data:application/octet-stream;base64," +
                             base64.b64encode(b"\0" * 1500000).decode(), "byteLength": 1500000})
        d["buffers"] = d.pop("buffers")  # last in the text, so the cut lands inside the URI
        text = json.dumps(d)
        path = os.path.join(out, "truncated.gltf")
        with open(path, "w") as f:
            f.write(text[: len(text) - 40])  # cut inside the long data URI's string
        print(path)
    elif case == "png_as_gltf":
        path = os.path.join(out, "not_json.gltf")
        with open(path, "wb") as f:
            f.write(png(4, 4))
        print(path)
    elif case == "absolute_uri":
        d["buffers"][0]["uri"] = "/etc/passwd"
        print(write_json(d, out, "absolute.gltf"))
    elif case == "sparse_2_31":
        d["accessors"][0]["sparse"] = {"count": 2 ** 31, "indices": {"bufferView": 0, "componentType": 5125},
                                       "values": {"bufferView": 0}}
        print(write_json(d, out, "sparse.gltf"))
    elif case.startswith("env_"):
        # Environment maps for --env FILE: 8 x 4, a sky of 1 with one texel spoiled.
        kind = case[len("env_"):]
        sky = lambda x, y: (1.0, 1.0, 1.0)
        spoiled = {"nan": float("nan"), "negative": -0.5, "inf": float("inf")}
        if kind in spoiled:
            data = exr_float_image(8, 4, lambda x, y: (1.0, spoiled[kind], 1.0) if (x, y) == (5, 2) else (1.0, 1.0, 1.0))
            name = kind + ".exr"
        elif kind == "good_exr":
            data, name = exr_float_image(8, 4, lambda x, y: (2.0, 1.0, 0.5) if y < 2 else (0.1, 0.1, 0.1)), "good.exr"
        elif kind == "truncated_exr":
            data, name = exr_float_image(8, 4, sky)[:-60], "truncated.exr"
        elif kind == "claims_exr":
            data, name = exr_header_only(30000, 30000, ["B", "G", "R"]), "claims.exr"
        elif kind == "good_hdr":
            data, name = radiance_hdr(8, 4, lambda x, y: (2.0, 1.0, 0.5) if y < 2 else (0.1, 0.1, 0.1)), "good.hdr"
        elif kind == "claims_hdr":
            data, name = radiance_hdr(8, 4, sky, claim=(30000, 30000)), "claims.hdr"
        elif kind == "text":
            data, name = b"P3 not an image\n", "text.exr"
        else:
            sys.exit("unknown case " + case)
        path = os.path.join(out, name)
        with open(path, "wb") as f:
            f.write(data)
        print(path)
    elif case in ("glb_v1", "glb_v2"):
        path = os.path.join(out, case + ".glb")
        with open(path, "wb") as f:
            f.write(glb(d, 1 if case == "glb_v1" else 2))
        print(path)
    else:
        sys.exit("unknown case " + case)


if __name__ == "__main__":
    main()
