#!/usr/bin/env python3
"""Scenes for tests/hostile/inputs_test.sh, each a few lines from scenes/cornell-box.gltf, so
no binary file is committed.

Usage: inputs_gen.py CASE CORNELL_BOX_GLTF OUT_DIR
Writes the case's files under OUT_DIR and prints the scene's path.

  external       OUT/scene/scene.gltf reading geometry.bin and tex/albedo.png (base colour
                 of material 0), both external files
  escape_URI     OUT/a/b/c/scene.gltf whose buffer has the uri URI (the geometry is copied to
                 OUT/outside/secret.bin, which a '../' can reach); URI may be percent-encoded
  escape_image   the same with the geometry inside and the image uri '../../../outside/a.png'
  link_outside   OUT/scene/scene.gltf whose buffer geometry.bin is a symlink to a file
                 outside the scene's folder
  link_inside    the same with a symlink to a file inside the folder (sub/real.bin)
  percent        OUT/scene/scene.gltf reading 'my geometry.bin' and 'tex/my albedo.png'
                 through the uris 'my%20geometry.bin' and 'tex/my%20albedo.png'
  corrupt_png    OUT/scene/scene.gltf whose base colour texture is a PNG cut after 20 bytes
  env_hdr        OUT/env/sky.hdr, a 4 x 2 grey Radiance HDR environment map
  control_names  OUT/names.gltf: a camera, a light, a material, a mesh and a node whose names
                 hold a newline and an ESC sequence, a second camera with an ESC sequence,
                 and an image uri with both (missing)
"""
import base64
import json
import os
import struct
import sys
import zlib

# A newline, then the ANSI sequence that turns the terminal red and the one that clears it.
HOSTILE = "evil\nname\x1b[31mRED\x1b[2J"


def png(width, height):
    """A grey 8-bit RGB PNG."""
    raw = b"".join(b"\x00" + b"\x80" * (3 * width) for _ in range(height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)


def geometry(d):
    """The cornell box's data-URI buffer as bytes."""
    return base64.b64decode(d["buffers"][0]["uri"].split(",", 1)[1])


def textured(d, image_uri):
    d["images"] = [{"uri": image_uri}]
    d["textures"] = [{"source": 0}]
    d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}


def scene_json(d, path):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(d, f)
    print(path)


def main():
    case, source, out = sys.argv[1], sys.argv[2], sys.argv[3]
    with open(source) as f:
        d = json.load(f)
    bin_bytes = geometry(d)
    if case == "external":
        write(os.path.join(out, "scene", "geometry.bin"), bin_bytes)
        write(os.path.join(out, "scene", "tex", "albedo.png"), png(4, 4))
        d["buffers"][0]["uri"] = "geometry.bin"
        textured(d, "tex/albedo.png")
        scene_json(d, os.path.join(out, "scene", "scene.gltf"))
    elif case.startswith("escape_") and case != "escape_image":
        write(os.path.join(out, "outside", "secret.bin"), bin_bytes)
        d["buffers"][0]["uri"] = case[len("escape_"):]
        scene_json(d, os.path.join(out, "a", "b", "c", "scene.gltf"))
    elif case == "escape_image":
        write(os.path.join(out, "outside", "a.png"), png(4, 4))
        write(os.path.join(out, "a", "b", "c", "geometry.bin"), bin_bytes)
        d["buffers"][0]["uri"] = "geometry.bin"
        textured(d, "../../../outside/a.png")
        scene_json(d, os.path.join(out, "a", "b", "c", "scene.gltf"))
    elif case in ("link_outside", "link_inside"):
        target = (os.path.join(out, "outside", "secret.bin") if case == "link_outside"
                  else os.path.join(out, "scene", "sub", "real.bin"))
        write(target, bin_bytes)
        os.makedirs(os.path.join(out, "scene"), exist_ok=True)
        os.symlink(target, os.path.join(out, "scene", "geometry.bin"))
        d["buffers"][0]["uri"] = "geometry.bin"
        scene_json(d, os.path.join(out, "scene", "scene.gltf"))
    elif case == "percent":
        write(os.path.join(out, "scene", "my geometry.bin"), bin_bytes)
        write(os.path.join(out, "scene", "tex", "my albedo.png"), png(4, 4))
        d["buffers"][0]["uri"] = "my%20geometry.bin"
        textured(d, "tex/my%20albedo.png")
        scene_json(d, os.path.join(out, "scene", "scene.gltf"))
    elif case == "corrupt_png":
        write(os.path.join(out, "scene", "tex", "broken.png"), png(4, 4)[:20])
        textured(d, "tex/broken.png")
        scene_json(d, os.path.join(out, "scene", "scene.gltf"))
    elif case == "env_hdr":
        # Flat (not run-length encoded) RGBE: 0.5 grey is mantissa 128, exponent 128.
        path = os.path.join(out, "env", "sky.hdr")
        write(path, b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 4\n" + b"\x80\x80\x80\x80" * 8)
        print(path)
    elif case == "control_names":
        d["cameras"][0]["name"] = HOSTILE
        # A second camera, so that parts rendered through each differ in tripla:camera.
        d["cameras"].append(dict(d["cameras"][0], name="second\x1b[2J"))
        camera_node = next(n for n in d["nodes"] if "camera" in n)
        d["nodes"].append(dict(camera_node, camera=1))
        d["scenes"][0]["nodes"].append(len(d["nodes"]) - 1)
        d["materials"][0]["name"] = HOSTILE
        d["meshes"][0]["name"] = HOSTILE
        d["nodes"][0]["name"] = HOSTILE
        d["extensionsUsed"].append("KHR_lights_punctual")
        d.setdefault("extensions", {})["KHR_lights_punctual"] = {
            "lights": [{"type": "point", "intensity": 1.0, "name": HOSTILE}]}
        d["nodes"].append({"translation": [0.278, 0.5, 0.279], "extensions": {"KHR_lights_punctual": {"light": 0}}})
        d["scenes"][0]["nodes"].append(len(d["nodes"]) - 1)
        textured(d, "missing\n\x1b[2J.png")
        d["images"][0]["name"] = HOSTILE
        scene_json(d, os.path.join(out, "names.gltf"))
    else:
        sys.exit("unknown case " + case)


if __name__ == "__main__":
    main()
