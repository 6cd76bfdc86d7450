#!/usr/bin/env python3
"""Inputs of tests/hostile/options_test.sh, each a few lines from scenes/cornell-box.gltf
or a tiny environment map, so no large file is committed. The image writers come from
tests/app/hostile_gen.py (imported, not copied).

Usage: options_gen.py CASE CORNELL_BOX_GLTF OUT_DIR
Writes OUT_DIR/<CASE>.<ext> and prints its path.
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "app"))
import hostile_gen  # noqa: E402


def main():
    case, source, out = sys.argv[1], sys.argv[2], sys.argv[3]
    with open(source) as f:
        d = json.load(f)
    if case == "env_bright_exr":
        # An 8 x 4 map whose brightest texel is 3e38 (finite, below float's 3.4e38), the
        # rest 1: fine alone, infinite once scaled by 10.
        path = os.path.join(out, "bright.exr")
        with open(path, "wb") as f:
            f.write(hostile_gen.exr_float_image(8, 4, lambda x, y: (3e38, 1, 1) if (x, y) == (5, 2) else (1, 1, 1)))
        print(path)
    elif case == "instanced_pair":
        # The short block drawn by a second node, stacked on the first: with the default
        # --instancing auto the mesh becomes a prototype traced through an instance, with
        # --instancing off both copies are world-space triangles.
        d["nodes"].append({"name": "short_block_copy", "mesh": 5, "translation": [0, 0.166, 0]})
        d["scenes"][0]["nodes"].append(len(d["nodes"]) - 1)
        path = os.path.join(out, "instanced_pair.gltf")
        with open(path, "w") as f:
            json.dump(d, f)
        print(path)
    else:
        sys.exit("options_gen.py: unknown case " + case)


if __name__ == "__main__":
    main()
