#!/usr/bin/env python3
"""Converts the glTF subset tripla's race scenes use into a Mitsuba 3 scene (XML + PLY).

A peer renderer for measuring only (tools/peer_race/README.md); not part of the product.
The subset: triangle meshes (mode 4, indexed or not) with POSITION and optional NORMAL,
node hierarchies (matrix or TRS), Lambertian materials (baseColorFactor; tripla's
Lambertian test is metallic 0 with KHR_materials_specular specularFactor 0), emission
(emissiveFactor x KHR_materials_emissive_strength, single sided, as tripla's area lights)
and one perspective camera. Anything else (textures, metals, alpha, punctual lights, a
double-sided emitter, no camera) is refused with a message naming it, so a race never
compares different scenes silently.

Conventions matched to tripla: vertices and normals in world space; the camera as
eye/target/up taken from its node's world transform (glTF cameras look along -Z with +Y
up); yfov as Mitsuba's fov with fov_axis y; box pixel filter; RGB; Mitsuba's max_depth
counts path vertices, so it is tripla's --max-depth + 1.

usage: gltf_to_mitsuba.py SCENE.gltf|.glb OUT_DIR --width W --height H --spp N
       --max-depth D [--seed S] [--sampler independent] [--env R G B]
       [--env-map FILE.exr [--env-scale S] [--env-rotate DEG]]
--env-map: Mitsuba's `envmap` emitter with to_world = rotation about +Y by DEG, which is
tripla's --env FILE --env-rotate DEG (both use OpenEXR's latitude-longitude convention:
+Y up, the image centre toward +Z; render/env_map_light.h). Mitsuba interpolates the map
bilinearly where tripla reads texels as constant: env_peer.py hands Mitsuba a copy
upsampled by repeating texels, so both see nearly the same radiance.
"""
import argparse
import base64
import json
import math
import os
import struct
import sys

COMPONENT = {5120: ('b', 1), 5121: ('B', 1), 5122: ('h', 2), 5123: ('H', 2), 5125: ('I', 4),
             5126: ('f', 4)}
WIDTH = {'SCALAR': 1, 'VEC2': 2, 'VEC3': 3, 'VEC4': 4, 'MAT4': 16}


class Unsupported(Exception):
    pass


def load(path):
    with open(path, 'rb') as f:
        data = f.read()
    if data[:4] == b'glTF':
        # GLB: 12-byte header, then a JSON chunk and an optional BIN chunk.
        offset, gltf, binary = 12, None, None
        while offset < len(data):
            length, kind = struct.unpack_from('<II', data, offset)
            chunk = data[offset + 8: offset + 8 + length]
            if kind == 0x4E4F534A:
                gltf = json.loads(chunk)
            elif kind == 0x004E4942:
                binary = chunk
            offset += 8 + length
        buffers = [binary if 'uri' not in b else read_uri(b['uri'], path) for b in gltf['buffers']]
    else:
        gltf = json.loads(data)
        buffers = [read_uri(b['uri'], path) for b in gltf.get('buffers', [])]
    return gltf, buffers


def read_uri(uri, path):
    if uri.startswith('data:'):
        return base64.b64decode(uri.split(',', 1)[1])
    with open(os.path.join(os.path.dirname(path), uri), 'rb') as f:
        return f.read()


def accessor(gltf, buffers, index):
    a = gltf['accessors'][index]
    if 'sparse' in a:
        raise Unsupported(f'accessor {index}: sparse accessors')
    fmt, size = COMPONENT[a['componentType']]
    n = WIDTH[a['type']]
    view = gltf['bufferViews'][a['bufferView']]
    buf = buffers[view['buffer']]
    base = view.get('byteOffset', 0) + a.get('byteOffset', 0)
    stride = view.get('byteStride', size * n)
    out = []
    for i in range(a['count']):
        out.append(struct.unpack_from('<' + fmt * n, buf, base + i * stride))
    if a.get('normalized'):
        raise Unsupported(f'accessor {index}: normalized integer attributes')
    return out


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def node_matrix(node):
    if 'matrix' in node:
        m = node['matrix']  # column major
        return [[m[c * 4 + r] for c in range(4)] for r in range(4)]
    t = node.get('translation', [0, 0, 0])
    x, y, z, w = node.get('rotation', [0, 0, 0, 1])
    s = node.get('scale', [1, 1, 1])
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    return [[r[i][0] * s[0], r[i][1] * s[1], r[i][2] * s[2], t[i]] for i in range(3)] + [[0, 0, 0, 1]]


def apply(m, p, w):
    return [m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3] * w for i in range(3)]


def normal_matrix(m):
    a = [row[:3] for row in m[:3]]
    det = (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
           + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))
    cof = [[(a[(i + 1) % 3][(j + 1) % 3] * a[(i + 2) % 3][(j + 2) % 3]
             - a[(i + 1) % 3][(j + 2) % 3] * a[(i + 2) % 3][(j + 1) % 3]) / det for j in range(3)] for i in range(3)]
    return cof  # inverse transpose = cofactor / det


def material_of(gltf, index):
    if index is None:
        return {'name': 'default', 'albedo': [1, 1, 1], 'emission': None}
    m = gltf['materials'][index]
    name = m.get('name', f'material{index}')
    pbr = m.get('pbrMetallicRoughness', {})
    ext = m.get('extensions', {})
    if pbr.get('metallicFactor', 1.0) != 0.0:
        raise Unsupported(f'material {name}: metallicFactor is not 0 (only Lambertian)')
    if ext.get('KHR_materials_specular', {}).get('specularFactor', 1.0) != 0.0:
        raise Unsupported(f'material {name}: not Lambertian (KHR_materials_specular specularFactor != 0)')
    for key in ('baseColorTexture', 'metallicRoughnessTexture'):
        if key in pbr:
            raise Unsupported(f'material {name}: {key}')
    for key in ('emissiveTexture', 'normalTexture', 'occlusionTexture'):
        if key in m:
            raise Unsupported(f'material {name}: {key}')
    if m.get('alphaMode', 'OPAQUE') != 'OPAQUE':
        raise Unsupported(f'material {name}: alphaMode {m["alphaMode"]}')
    strength = ext.get('KHR_materials_emissive_strength', {}).get('emissiveStrength', 1.0)
    e = [c * strength for c in m.get('emissiveFactor', [0, 0, 0])]
    emission = e if any(c > 0 for c in e) else None
    if emission and m.get('doubleSided', False):
        raise Unsupported(f'material {name}: a double-sided emitter (Mitsuba area lights are one sided)')
    return {'name': name, 'albedo': pbr.get('baseColorFactor', [1, 1, 1, 1])[:3], 'emission': emission}


def write_ply(path, positions, normals, triangles):
    with open(path, 'wb') as f:
        header = ['ply', 'format binary_little_endian 1.0', f'element vertex {len(positions)}',
                  'property float x', 'property float y', 'property float z']
        if normals:
            header += ['property float nx', 'property float ny', 'property float nz']
        header += [f'element face {len(triangles)}', 'property list uchar int vertex_indices', 'end_header']
        f.write(('\n'.join(header) + '\n').encode())
        for i, p in enumerate(positions):
            f.write(struct.pack('<3f', *p))
            if normals:
                f.write(struct.pack('<3f', *normals[i]))
        for t in triangles:
            f.write(struct.pack('<B3i', 3, *t))


def convert(scene_path, out_dir, args):
    gltf, buffers = load(scene_path)
    if gltf.get('extensionsUsed') and 'KHR_lights_punctual' in gltf['extensionsUsed']:
        raise Unsupported('KHR_lights_punctual lights')
    os.makedirs(out_dir, exist_ok=True)
    shapes, camera, triangles_total = [], None, 0
    scene = gltf['scenes'][gltf.get('scene', 0)]
    stack = [(n, [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) for n in scene['nodes']]
    while stack:
        index, parent = stack.pop()
        node = gltf['nodes'][index]
        world = mat_mul(parent, node_matrix(node))
        for child in node.get('children', []):
            stack.append((child, world))
        if 'camera' in node and camera is None:
            cam = gltf['cameras'][node['camera']]
            if cam['type'] != 'perspective':
                raise Unsupported(f'camera {cam.get("name", node["camera"])}: {cam["type"]}')
            eye = apply(world, [0, 0, 0], 1)
            forward = apply(world, [0, 0, -1], 0)
            up = apply(world, [0, 1, 0], 0)
            camera = {'eye': eye, 'target': [eye[i] + forward[i] for i in range(3)], 'up': up,
                      'yfov_deg': math.degrees(cam['perspective']['yfov'])}
        if 'mesh' not in node:
            continue
        nm = normal_matrix(world)
        for k, prim in enumerate(gltf['meshes'][node['mesh']]['primitives']):
            if prim.get('mode', 4) != 4:
                raise Unsupported(f'mesh {node["mesh"]} primitive {k}: mode {prim["mode"]} (only triangles)')
            pos = [apply(world, p, 1) for p in accessor(gltf, buffers, prim['attributes']['POSITION'])]
            nrm = None
            if 'NORMAL' in prim['attributes']:
                nrm = []
                for n in accessor(gltf, buffers, prim['attributes']['NORMAL']):
                    v = [sum(nm[i][j] * n[j] for j in range(3)) for i in range(3)]
                    length = math.sqrt(sum(c * c for c in v)) or 1.0
                    nrm.append([c / length for c in v])
            if 'indices' in prim:
                idx = [i[0] for i in accessor(gltf, buffers, prim['indices'])]
            else:
                idx = list(range(len(pos)))
            tris = [idx[i:i + 3] for i in range(0, len(idx) - 2, 3)]
            triangles_total += len(tris)
            ply = f'shape{len(shapes)}.ply'
            write_ply(os.path.join(out_dir, ply), pos, nrm, tris)
            shapes.append((ply, material_of(gltf, prim.get('material'))))
    if camera is None:
        raise Unsupported('no camera (tripla would frame the scene itself; the race needs a fixed camera)')

    def rgb(v):
        return ', '.join(f'{c:.9g}' for c in v)

    def vec(v):
        return ', '.join(f'{c:.9g}' for c in v)

    # spp and seed are XML parameters ($spp, $seed) so one file serves every render of a race.
    lines = ['<scene version="3.0.0">',
             f'  <default name="spp" value="{args.spp}"/>',
             f'  <default name="seed" value="{args.seed}"/>',
             f'  <integrator type="path"><integer name="max_depth" value="{args.max_depth + 1}"/></integrator>',
             '  <sensor type="perspective">',
             f'    <float name="fov" value="{camera["yfov_deg"]:.9g}"/>',
             '    <string name="fov_axis" value="y"/>',
             '    <float name="near_clip" value="0.001"/>',
             '    <transform name="to_world">',
             f'      <lookat origin="{vec(camera["eye"])}" target="{vec(camera["target"])}" up="{vec(camera["up"])}"/>',
             '    </transform>',
             f'    <sampler type="{args.sampler}"><integer name="sample_count" value="$spp"/>'
             '<integer name="seed" value="$seed"/></sampler>',
             f'    <film type="hdrfilm"><integer name="width" value="{args.width}"/>'
             f'<integer name="height" value="{args.height}"/><rfilter type="box"/>'
             '<string name="pixel_format" value="rgb"/><string name="component_format" value="float32"/></film>',
             '  </sensor>']
    if args.env_map:
        lines.append(f'  <emitter type="envmap"><string name="filename" value="{os.path.abspath(args.env_map)}"/>'
                     f'<float name="scale" value="{args.env_scale:.9g}"/>'
                     f'<transform name="to_world"><rotate y="1" angle="{args.env_rotate:.9g}"/></transform></emitter>')
    elif args.env and any(c > 0 for c in args.env):
        lines.append(f'  <emitter type="constant"><rgb name="radiance" value="{rgb(args.env)}"/></emitter>')
    for ply, m in shapes:
        lines.append(f'  <shape type="ply"><string name="filename" value="{ply}"/>')
        lines.append(f'    <bsdf type="diffuse"><rgb name="reflectance" value="{rgb(m["albedo"])}"/></bsdf>')
        if m['emission']:
            lines.append(f'    <emitter type="area"><rgb name="radiance" value="{rgb(m["emission"])}"/></emitter>')
        lines.append('  </shape>')
    lines.append('</scene>')
    with open(os.path.join(out_dir, 'scene.xml'), 'w') as f:
        f.write('\n'.join(lines) + '\n')
    return triangles_total


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('scene')
    p.add_argument('out_dir')
    p.add_argument('--width', type=int, required=True)
    p.add_argument('--height', type=int, required=True)
    p.add_argument('--spp', type=int, required=True)
    p.add_argument('--max-depth', type=int, required=True, help="tripla's --max-depth")
    p.add_argument('--seed', type=int, default=0)
    p.add_argument('--sampler', default='independent')
    p.add_argument('--env', type=float, nargs=3, default=None)
    p.add_argument('--env-map', default=None, help='latitude-longitude EXR (Mitsuba envmap)')
    p.add_argument('--env-scale', type=float, default=1.0)
    p.add_argument('--env-rotate', type=float, default=0.0, help='degrees about +Y')
    args = p.parse_args()
    try:
        n = convert(args.scene, args.out_dir, args)
    except Unsupported as e:
        sys.exit(f'gltf_to_mitsuba: {args.scene}: not in the supported subset: {e}')
    print(f'{args.out_dir}/scene.xml: {n} triangles')


if __name__ == '__main__':
    main()
