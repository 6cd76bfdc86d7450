#!/usr/bin/env python3
"""Makes a race scene from a fetched mesh: the mesh (every node flattened to world space,
scaled to fit a unit box, standing on the ground) with Lambertian white, a ground quad and
a single-sided area light above it, and a perspective camera. The glTF it writes is in
gltf_to_mitsuba.py's subset, so both renderers get the same scene. Not part of the product.

usage: compose_scene.py MESH.glb|.gltf OUT.gltf|OUT.glb [--aspect 1.3333] [--no-area-light]
(OUT.glb: binary glTF, the buffer as its BIN chunk, as Mitsuba gets binary PLY; OUT.gltf: the
buffer as a base64 data URI, which tinygltf decodes a character at a time: slow to load)
(--no-area-light: the mesh and ground only, for scenes lit by an environment map; env_peer.py)
"""
import argparse
import base64
import json
import math
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gltf_to_mitsuba as g  # noqa: E402


def flatten(path):
    gltf, buffers = g.load(path)
    positions, normals, indices, with_normals = [], [], [], True
    scene = gltf['scenes'][gltf.get('scene', 0)]
    stack = [(n, [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) for n in scene['nodes']]
    while stack:
        index, parent = stack.pop()
        node = gltf['nodes'][index]
        world = g.mat_mul(parent, g.node_matrix(node))
        stack += [(c, world) for c in node.get('children', [])]
        if 'mesh' not in node:
            continue
        nm = g.normal_matrix(world)
        for prim in gltf['meshes'][node['mesh']]['primitives']:
            if prim.get('mode', 4) != 4:
                continue
            base = len(positions)
            pos = g.accessor(gltf, buffers, prim['attributes']['POSITION'])
            positions += [g.apply(world, p, 1) for p in pos]
            if 'NORMAL' in prim['attributes']:
                for n in g.accessor(gltf, buffers, prim['attributes']['NORMAL']):
                    v = [sum(nm[i][j] * n[j] for j in range(3)) for i in range(3)]
                    length = math.sqrt(sum(c * c for c in v)) or 1.0
                    normals.append([c / length for c in v])
            else:
                with_normals = False
            idx = ([i[0] for i in g.accessor(gltf, buffers, prim['indices'])] if 'indices' in prim
                   else list(range(len(pos))))
            indices += [base + i for i in idx[: len(idx) // 3 * 3]]
    return positions, (normals if with_normals else None), indices


def write_glb(path, gltf, blob):
    """glTF 2.0 sec. 4.4: a 12-byte header, a JSON chunk padded with spaces and a BIN chunk
    padded with zeros, both to 4 bytes."""
    text = json.dumps(gltf, separators=(',', ':')).encode()
    text += b' ' * (-len(text) % 4)
    blob += b'\0' * (-len(blob) % 4)
    total = 12 + 8 + len(text) + 8 + len(blob)
    with open(path, 'wb') as f:
        f.write(struct.pack('<III', 0x46546C67, 2, total))
        f.write(struct.pack('<II', len(text), 0x4E4F534A) + text)
        f.write(struct.pack('<II', len(blob), 0x004E4942) + blob)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('mesh')
    p.add_argument('out')
    p.add_argument('--aspect', type=float, default=4 / 3)
    p.add_argument('--no-area-light', action='store_true', help='leave the area light out')
    a = p.parse_args()
    pos, nrm, idx = flatten(a.mesh)
    lo = [min(v[i] for v in pos) for i in range(3)]
    hi = [max(v[i] for v in pos) for i in range(3)]
    scale = 1.0 / max(hi[i] - lo[i] for i in range(3))
    centre = [(lo[0] + hi[0]) / 2, lo[1], (lo[2] + hi[2]) / 2]
    pos = [[(v[i] - centre[i]) * scale for i in range(3)] for v in pos]
    # Ground (y = 0, normal +y) and light (y = 2, 0.8 x 0.8, facing down): counter-clockwise
    # seen from the side the normal points to.
    ground = [[-3, 0, -3], [-3, 0, 3], [3, 0, 3], [3, 0, -3]]
    light = [[-0.4, 2, -0.4], [0.4, 2, -0.4], [0.4, 2, 0.4], [-0.4, 2, 0.4]]
    blob, views, accessors = bytearray(), [], []

    def add(values, fmt, kind, gl_type, target, with_bounds=False):
        offset = len(blob)
        for v in values:
            blob.extend(struct.pack('<' + fmt * (len(v) if isinstance(v, list) else 1), *(v if isinstance(v, list) else [v])))
        while len(blob) % 4:
            blob.append(0)
        views.append({'buffer': 0, 'byteOffset': offset, 'byteLength': len(blob) - offset, 'target': target})
        acc = {'bufferView': len(views) - 1, 'componentType': gl_type, 'count': len(values), 'type': kind}
        if with_bounds:
            acc['min'] = [min(v[i] for v in values) for i in range(3)]
            acc['max'] = [max(v[i] for v in values) for i in range(3)]
        accessors.append(acc)
        return len(accessors) - 1

    def primitive(positions, normals, indices, material):
        attrs = {'POSITION': add(positions, 'f', 'VEC3', 5126, 34962, True)}
        if normals:
            attrs['NORMAL'] = add(normals, 'f', 'VEC3', 5126, 34962)
        return {'attributes': attrs, 'indices': add(indices, 'I', 'SCALAR', 5125, 34963), 'material': material}

    lambert = {'metallicFactor': 0.0, 'roughnessFactor': 1.0}
    spec = {'KHR_materials_specular': {'specularFactor': 0.0}}
    materials = [
        {'name': 'mesh', 'pbrMetallicRoughness': dict(lambert, baseColorFactor=[0.7, 0.7, 0.7, 1]), 'extensions': spec},
        {'name': 'ground', 'pbrMetallicRoughness': dict(lambert, baseColorFactor=[0.5, 0.5, 0.5, 1]), 'extensions': spec},
        {'name': 'light', 'pbrMetallicRoughness': dict(lambert, baseColorFactor=[0, 0, 0, 1]),
         'emissiveFactor': [1, 1, 1], 'extensions': dict(spec, KHR_materials_emissive_strength={'emissiveStrength': 20.0})},
    ]
    quad = [0, 1, 2, 0, 2, 3]
    meshes = [{'name': 'mesh', 'primitives': [primitive(pos, nrm, idx, 0)]},
              {'name': 'ground', 'primitives': [primitive(ground, [[0, 1, 0]] * 4, quad, 1)]},
              {'name': 'light', 'primitives': [primitive(light, [[0, -1, 0]] * 4, quad, 2)]}]
    # Camera at (0, 0.9, 2.2) looking at (0, 0.35, 0): rotation about x by atan(0.55 / 2.2).
    pitch = -math.atan2(0.9 - 0.35, 2.2)
    camera_node = {'name': 'camera', 'camera': 0, 'translation': [0, 0.9, 2.2],
                   'rotation': [math.sin(pitch / 2), 0, 0, math.cos(pitch / 2)]}
    nodes = [{'name': 'mesh', 'mesh': 0}, {'name': 'ground', 'mesh': 1}, {'name': 'light', 'mesh': 2}, camera_node]
    if a.no_area_light:
        meshes, nodes = meshes[:2], nodes[:2] + nodes[3:]
    gltf = {'asset': {'version': '2.0', 'generator': 'tripla tools/peer_race/compose_scene.py'},
            'extensionsUsed': ['KHR_materials_specular', 'KHR_materials_emissive_strength'],
            'scene': 0, 'scenes': [{'nodes': list(range(len(nodes)))}],
            'nodes': nodes,
            'meshes': meshes, 'materials': materials, 'accessors': accessors, 'bufferViews': views,
            'buffers': [{'byteLength': len(blob)}],
            'cameras': [{'name': 'view', 'type': 'perspective',
                         'perspective': {'yfov': math.radians(40), 'aspectRatio': a.aspect, 'znear': 0.01}}]}
    if a.out.endswith('.glb'):
        write_glb(a.out, gltf, bytes(blob))
    else:
        gltf['buffers'][0]['uri'] = 'data:application/octet-stream;base64,' + base64.b64encode(bytes(blob)).decode()
        with open(a.out, 'w') as f:
            json.dump(gltf, f)
    print(f'{a.out}: {len(idx) // 3 + (2 if a.no_area_light else 4)} triangles')


if __name__ == '__main__':
    main()
