#!/usr/bin/env python3
"""Converts an OFF mesh (Geomview's format, as in Debian's libcgal-demo data) to a minimal
glTF 2.0 binary: one mesh of one TRIANGLES primitive (float32 POSITION, uint32 indices),
one node, no material and no camera (tripla_bench_rays then frames the bounds with
frame_bounds). Polygons with more than three vertices are fanned from their first vertex,
so triangle k of the file's faces keeps its place in the RAYS.md primID order. Closedness
is a property of the indices, which are copied unchanged: a closed OFF mesh stays closed.

Standard library only (tools/fetch_scenes.sh calls it with the system python3).
Usage: off_to_glb.py mesh.off out.glb
"""
import json
import struct
import sys


def read_off(path):
    with open(path) as f:
        words = f.read().split()
    # The header is "OFF" followed by the counts, or "OFF<nv>" run together by some writers.
    if not words or not words[0].startswith('OFF'):
        sys.exit('off_to_glb: %s is not an OFF file' % path)
    rest = words[0][3:]
    pos = 1
    if rest:
        words = [rest] + words[1:]
        pos = 0
    nv, nf = int(words[pos]), int(words[pos + 1])
    pos += 3  # the edge count is not used
    verts = [tuple(float(c) for c in words[pos + 3 * i:pos + 3 * i + 3]) for i in range(nv)]
    pos += 3 * nv
    tris = []
    for _ in range(nf):
        n = int(words[pos])
        idx = [int(c) for c in words[pos + 1:pos + 1 + n]]
        pos += 1 + n
        tris += [(idx[0], idx[k], idx[k + 1]) for k in range(1, n - 1)]
    return verts, tris


def write_glb(path, verts, tris):
    vbytes = b''.join(struct.pack('<3f', *v) for v in verts)
    ibytes = b''.join(struct.pack('<3I', *t) for t in tris)
    # float32 min/max, as the accessor's data holds them (glTF requires both for POSITION).
    f32 = [struct.unpack('<3f', struct.pack('<3f', *v)) for v in verts]
    lo = [min(v[a] for v in f32) for a in range(3)]
    hi = [max(v[a] for v in f32) for a in range(3)]
    gltf = {
        'asset': {'version': '2.0', 'generator': 'tripla tools/off_to_glb.py'},
        'scene': 0,
        'scenes': [{'nodes': [0]}],
        'nodes': [{'mesh': 0}],
        'meshes': [{'primitives': [{'attributes': {'POSITION': 0}, 'indices': 1, 'mode': 4}]}],
        'buffers': [{'byteLength': len(vbytes) + len(ibytes)}],
        'bufferViews': [
            {'buffer': 0, 'byteOffset': 0, 'byteLength': len(vbytes), 'target': 34962},
            {'buffer': 0, 'byteOffset': len(vbytes), 'byteLength': len(ibytes), 'target': 34963},
        ],
        'accessors': [
            {'bufferView': 0, 'componentType': 5126, 'count': len(verts), 'type': 'VEC3',
             'min': lo, 'max': hi},
            {'bufferView': 1, 'componentType': 5125, 'count': 3 * len(tris), 'type': 'SCALAR'},
        ],
    }
    js = json.dumps(gltf, separators=(',', ':')).encode()
    js += b' ' * (-len(js) % 4)  # chunks are 4-byte aligned; JSON pads with spaces
    binary = vbytes + ibytes     # 12-byte records: already a multiple of 4
    total = 12 + 8 + len(js) + 8 + len(binary)
    with open(path, 'wb') as f:
        f.write(struct.pack('<4sII', b'glTF', 2, total))
        f.write(struct.pack('<I4s', len(js), b'JSON') + js)
        f.write(struct.pack('<I4s', len(binary), b'BIN\0') + binary)


def main():
    if len(sys.argv) != 3:
        sys.exit('usage: off_to_glb.py mesh.off out.glb')
    verts, tris = read_off(sys.argv[1])
    write_glb(sys.argv[2], verts, tris)
    print('off_to_glb: %s: %d vertices, %d triangles' % (sys.argv[2], len(verts), len(tris)))


if __name__ == '__main__':
    main()
