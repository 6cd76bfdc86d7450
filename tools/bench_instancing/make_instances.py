#!/usr/bin/env python3
"""Makes an instancing benchmark scene: one mesh drawn by N nodes on a square grid,
each turned about y and scaled by a seeded random amount, plus a camera looking down on the
grid. The mesh is a procedural UV sphere of exactly --triangles triangles (rounded to
2 x segments x (rings - 1), see below) or a fetched mesh (--mesh, flattened and scaled to a
unit box). The nodes share the mesh, so the .glb holds it once; `tripla --instancing auto`
traces it through the two-level BVH, `--instancing off` copies it per node. Not part of the
product.

usage: make_instances.py OUT.glb --instances N [--triangles T | --mesh MESH.glb] [--seed S]
"""
import argparse
import math
import os
import random
import struct
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'peer_race'))
import compose_scene  # noqa: E402


def sphere(triangles):
    """A UV sphere of radius 0.5 with shared vertices: `segments` around, `rings` bands; the
    two pole bands are fans (one triangle per segment), the others two per segment, so it has
    2 segments (rings - 1) triangles: exactly `triangles` when it is even, with rings - 1 the
    divisor of triangles / 2 nearest sqrt(triangles / 4), so that segments ~ 2 rings (square
    cells: the equator is twice as long as a meridian)."""
    half = max(3, triangles // 2)
    band = min((d for d in range(1, half + 1) if half % d == 0 and half // d >= 3),
               key=lambda d: abs(d - math.sqrt(half / 2.0)))
    rings, segments = band + 1, half // band
    pos = [[0.0, 0.5, 0.0]]
    for r in range(1, rings):
        theta = math.pi * r / rings
        for s in range(segments):
            phi = 2 * math.pi * s / segments
            pos.append([0.5 * math.sin(theta) * math.cos(phi), 0.5 * math.cos(theta),
                        -0.5 * math.sin(theta) * math.sin(phi)])
    pos.append([0.0, -0.5, 0.0])
    bottom = len(pos) - 1
    at = lambda r, s: 1 + (r - 1) * segments + s % segments
    idx = []
    for s in range(segments):
        idx += [0, at(1, s), at(1, s + 1)]
    for r in range(1, rings - 1):
        for s in range(segments):
            a, b, c, d = at(r, s), at(r + 1, s), at(r + 1, s + 1), at(r, s + 1)
            idx += [a, b, c, a, c, d]
    for s in range(segments):
        idx += [bottom, at(rings - 1, s + 1), at(rings - 1, s)]
    return pos, idx


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('out')
    p.add_argument('--instances', type=int, required=True)
    p.add_argument('--triangles', type=int, default=100_000)
    p.add_argument('--mesh', help='a fetched .glb instead of the sphere')
    p.add_argument('--seed', type=int, default=1)
    a = p.parse_args()

    if a.mesh:
        pos, _, idx = compose_scene.flatten(a.mesh)
        lo = [min(v[i] for v in pos) for i in range(3)]
        hi = [max(v[i] for v in pos) for i in range(3)]
        k = 1.0 / max(hi[i] - lo[i] for i in range(3))
        pos = [[(v[i] - (lo[i] + hi[i]) / 2) * k for i in range(3)] for v in pos]
        name = os.path.splitext(os.path.basename(a.mesh))[0]
    else:
        pos, idx = sphere(a.triangles)
        name = 'sphere'
    blob = bytearray(struct.pack('<%df' % (3 * len(pos)), *[c for v in pos for c in v]))
    index_offset = len(blob)
    blob += struct.pack('<%dI' % len(idx), *idx)
    accessors = [
        {'bufferView': 0, 'componentType': 5126, 'count': len(pos), 'type': 'VEC3',
         'min': [min(v[i] for v in pos) for i in range(3)], 'max': [max(v[i] for v in pos) for i in range(3)]},
        {'bufferView': 1, 'componentType': 5125, 'count': len(idx), 'type': 'SCALAR'}]
    views = [{'buffer': 0, 'byteOffset': 0, 'byteLength': index_offset, 'target': 34962},
             {'buffer': 0, 'byteOffset': index_offset, 'byteLength': len(blob) - index_offset, 'target': 34963}]
    material = {'name': 'white', 'pbrMetallicRoughness': {'baseColorFactor': [0.8, 0.8, 0.8, 1.0],
                                                         'metallicFactor': 0.0, 'roughnessFactor': 1.0}}
    rng = random.Random(a.seed)
    side = math.ceil(math.sqrt(a.instances))
    spacing = 1.25
    nodes = []
    for k in range(a.instances):
        x, z = k % side, k // side
        angle = rng.uniform(0, 2 * math.pi)
        s = rng.uniform(0.8, 1.2)
        nodes.append({'mesh': 0, 'translation': [(x - (side - 1) / 2) * spacing, 0.0, (z - (side - 1) / 2) * spacing],
                      'rotation': [0.0, math.sin(angle / 2), 0.0, math.cos(angle / 2)], 'scale': [s, s, s]})
    extent = side * spacing
    pitch = math.radians(-35)
    nodes.append({'camera': 0, 'translation': [0.0, 0.45 * extent + 1.0, 0.75 * extent + 1.0],
                  'rotation': [math.sin(pitch / 2), 0.0, 0.0, math.cos(pitch / 2)]})
    gltf = {
        'asset': {'version': '2.0', 'generator': 'tripla tools/bench_instancing/make_instances.py'},
        'scene': 0, 'scenes': [{'nodes': list(range(len(nodes)))}], 'nodes': nodes,
        'meshes': [{'name': name, 'primitives': [{'attributes': {'POSITION': 0}, 'indices': 1, 'material': 0}]}],
        'materials': [material],
        'cameras': [{'type': 'perspective', 'perspective': {'yfov': math.radians(60), 'znear': 0.01}}],
        'accessors': accessors, 'bufferViews': views, 'buffers': [{'byteLength': len(blob)}],
    }
    compose_scene.write_glb(a.out, gltf, bytes(blob))
    print('%s: %d instances of a %d-triangle %s (%d triangles drawn), %d bytes' % (
        a.out, a.instances, len(idx) // 3, name, a.instances * (len(idx) // 3), os.path.getsize(a.out)))


if __name__ == '__main__':
    main()
