#!/usr/bin/env python3
"""Makes a large benchmark scene (at least 5 M triangles by default) from fetched meshes: each
mesh flattened once and scaled to a unit box, then placed side by side on a square grid of
nodes, cycling through the meshes, until the triangle count reaches --min-triangles. The
nodes share the meshes, so the .glb stays small (a few MB); tripla's loader flattens every
node into world-space triangles, as the bench needs. Not part of the product.

usage: make_big_scene.py OUT.glb MESH.glb [MESH.glb ...] [--min-triangles 5000000]
"""
import argparse
import math
import os
import struct
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'peer_race'))
import compose_scene  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('out')
    p.add_argument('meshes', nargs='+')
    p.add_argument('--min-triangles', type=int, default=5_000_000)
    p.add_argument('--spacing', type=float, default=1.25, help='grid pitch in unit boxes')
    a = p.parse_args()

    blob, views, accessors, meshes, counts = bytearray(), [], [], [], []
    for path in a.meshes:
        pos, _, idx = compose_scene.flatten(path)
        lo = [min(v[i] for v in pos) for i in range(3)]
        hi = [max(v[i] for v in pos) for i in range(3)]
        scale = 1.0 / max(hi[i] - lo[i] for i in range(3))
        pos = [[(v[i] - (lo[i] + hi[i]) / 2) * scale for i in range(3)] for v in pos]
        offset = len(blob)
        blob.extend(struct.pack('<%df' % (3 * len(pos)), *[c for v in pos for c in v]))
        views.append({'buffer': 0, 'byteOffset': offset, 'byteLength': len(blob) - offset, 'target': 34962})
        accessors.append({'bufferView': len(views) - 1, 'componentType': 5126, 'count': len(pos), 'type': 'VEC3',
                          'min': [min(v[i] for v in pos) for i in range(3)],
                          'max': [max(v[i] for v in pos) for i in range(3)]})
        offset = len(blob)
        blob.extend(struct.pack('<%dI' % len(idx), *idx))
        views.append({'buffer': 0, 'byteOffset': offset, 'byteLength': len(blob) - offset, 'target': 34963})
        accessors.append({'bufferView': len(views) - 1, 'componentType': 5125, 'count': len(idx), 'type': 'SCALAR'})
        meshes.append({'name': os.path.splitext(os.path.basename(path))[0],
                       'primitives': [{'attributes': {'POSITION': len(accessors) - 2}, 'indices': len(accessors) - 1}]})
        counts.append(len(idx) // 3)

    placed, total = [], 0
    while total < a.min_triangles:
        placed.append(len(placed) % len(meshes))
        total += counts[placed[-1]]
    side = math.ceil(math.sqrt(len(placed)))
    nodes = []
    for k, m in enumerate(placed):
        x, z = k % side, k // side
        nodes.append({'mesh': m, 'translation': [(x - (side - 1) / 2) * a.spacing, 0.0, (z - (side - 1) / 2) * a.spacing]})
    extent = side * a.spacing
    # A camera looking down at the grid from above one corner, so primary rays cover it.
    pitch = math.radians(-35)
    nodes.append({'camera': 0, 'translation': [0.0, 0.45 * extent, 0.75 * extent],
                  'rotation': [math.sin(pitch / 2), 0.0, 0.0, math.cos(pitch / 2)]})
    gltf = {
        'asset': {'version': '2.0', 'generator': 'tripla tools/bench_rays/make_big_scene.py'},
        'scene': 0, 'scenes': [{'nodes': list(range(len(nodes)))}], 'nodes': nodes, 'meshes': meshes,
        'cameras': [{'type': 'perspective', 'perspective': {'yfov': math.radians(60), 'znear': 0.01}}],
        'accessors': accessors, 'bufferViews': views, 'buffers': [{'byteLength': len(blob)}],
    }
    compose_scene.write_glb(a.out, gltf, bytes(blob))
    print('%s: %d triangles in %d nodes (%s), %d bytes' % (
        a.out, total, len(placed), ', '.join('%d x %s' % (placed.count(i), m['name']) for i, m in enumerate(meshes)),
        os.path.getsize(a.out)))


if __name__ == '__main__':
    main()
