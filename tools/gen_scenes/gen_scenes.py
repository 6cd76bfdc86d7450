#!/usr/bin/env python3
"""Writes tripla's own glTF 2.0 scenes (scenes/*.gltf), byte for byte reproducibly.

Usage: gen_scenes.py [--out DIR]   (default: the repository's scenes/ folder)

Each scene is one .gltf file with its buffer and images embedded as data URIs, so a scene
is a single committed file. Only the Python standard library is used; the PNG writer is
the minimal one of the PNG spec (8-bit RGBA, filter 0, zlib level 9). The output depends
only on this script: floats are packed as float32 little-endian, JSON keys keep insertion
order, and the JSON text is written with fixed separators.
tests/unit/scene/scenes_test.cpp regenerates the scenes and compares them with the
committed files; scenes/README.md says what each scene exercises.
"""
import argparse
import base64
import json
import math
import os
import struct
import zlib

FLOAT = 5126
UNSIGNED_SHORT = 5123
ARRAY_BUFFER = 34962
ELEMENT_ARRAY_BUFFER = 34963
TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN = 4, 5, 6
NEAREST, LINEAR = 9728, 9729
REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT = 10497, 33071, 33648


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def normalize(a):
    n = math.sqrt(dot(a, a))
    return [a[0] / n, a[1] / n, a[2] / n]


def f32(x):
    """x rounded to float32, so that min/max in the JSON equal the stored values."""
    return struct.unpack('<f', struct.pack('<f', x))[0]


class Gltf:
    """Accumulates one glTF document and its single binary buffer."""

    def __init__(self):
        self.doc = {
            'asset': {'version': '2.0', 'generator': 'tripla tools/gen_scenes/gen_scenes.py'},
            'scene': 0,
            'scenes': [{'nodes': []}],
            'nodes': [],
            'meshes': [],
            'materials': [],
            'accessors': [],
            'bufferViews': [],
            'buffers': [],
        }
        self.bin = bytearray()
        self.extensions = set()

    def _view(self, data, target=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        view = {'buffer': 0, 'byteOffset': len(self.bin), 'byteLength': len(data)}
        if target is not None:
            view['target'] = target
        self.bin += data
        self.doc['bufferViews'].append(view)
        return len(self.doc['bufferViews']) - 1

    def vec_accessor(self, rows, with_bounds=False):
        n = len(rows[0])
        data = b''.join(struct.pack('<' + 'f' * n, *r) for r in rows)
        acc = {'bufferView': self._view(data, ARRAY_BUFFER), 'componentType': FLOAT,
               'count': len(rows), 'type': {2: 'VEC2', 3: 'VEC3'}[n]}
        if with_bounds:  # glTF requires min/max on POSITION
            acc['min'] = [min(f32(r[i]) for r in rows) for i in range(n)]
            acc['max'] = [max(f32(r[i]) for r in rows) for i in range(n)]
        self.doc['accessors'].append(acc)
        return len(self.doc['accessors']) - 1

    def index_accessor(self, indices):
        data = struct.pack('<' + 'H' * len(indices), *indices)
        self.doc['accessors'].append({'bufferView': self._view(data, ELEMENT_ARRAY_BUFFER),
                                      'componentType': UNSIGNED_SHORT, 'count': len(indices),
                                      'type': 'SCALAR'})
        return len(self.doc['accessors']) - 1

    def material(self, **m):
        self.doc['materials'].append(m)
        return len(self.doc['materials']) - 1

    def mesh(self, name, positions, normals, indices, material, uvs=None, mode=TRIANGLES):
        attributes = {'POSITION': self.vec_accessor(positions, True),
                      'NORMAL': self.vec_accessor(normals)}
        if uvs is not None:
            attributes['TEXCOORD_0'] = self.vec_accessor(uvs)
        prim = {'attributes': attributes, 'material': material}
        if indices is not None:
            prim['indices'] = self.index_accessor(indices)
        if mode != TRIANGLES:
            prim['mode'] = mode
        self.doc['meshes'].append({'name': name, 'primitives': [prim]})
        return len(self.doc['meshes']) - 1

    def node(self, **n):
        self.doc['nodes'].append(n)
        self.doc['scenes'][0]['nodes'].append(len(self.doc['nodes']) - 1)
        return len(self.doc['nodes']) - 1

    def camera(self, cam):
        self.doc.setdefault('cameras', []).append(cam)
        return len(self.doc['cameras']) - 1

    def png_texture(self, name, width, height, pixel, sampler):
        """Adds an image (PNG in the buffer) and a texture; pixel(x, y) -> (r, g, b, a)."""
        raw = bytearray()
        for y in range(height):
            raw.append(0)  # filter type 0 (None) for every scanline
            for x in range(width):
                raw += bytes(pixel(x, y))

        def chunk(kind, payload):
            body = kind + payload
            return struct.pack('>I', len(payload)) + body + struct.pack('>I', zlib.crc32(body))

        png = (b'\x89PNG\r\n\x1a\n' +
               chunk(b'IHDR', struct.pack('>IIBBBBB', width, height, 8, 6, 0, 0, 0)) +
               chunk(b'IDAT', zlib.compress(bytes(raw), 9)) + chunk(b'IEND', b''))
        self.doc.setdefault('images', []).append(
            {'name': name, 'mimeType': 'image/png', 'bufferView': self._view(png)})
        self.doc.setdefault('samplers', []).append(sampler)
        self.doc.setdefault('textures', []).append(
            {'sampler': len(self.doc['samplers']) - 1, 'source': len(self.doc['images']) - 1})
        return len(self.doc['textures']) - 1

    def write(self, path):
        doc = dict(self.doc)
        if self.extensions:
            doc['extensionsUsed'] = sorted(self.extensions)
        doc['buffers'] = [{'byteLength': len(self.bin),
                           'uri': 'data:application/octet-stream;base64,' +
                                  base64.b64encode(bytes(self.bin)).decode('ascii')}]
        doc = {k: v for k, v in doc.items() if v != []}
        with open(path, 'w', encoding='ascii', newline='\n') as f:
            f.write(json.dumps(doc, indent=1, separators=(',', ': ')) + '\n')


def quads_mesh(quads, facing):
    """Flat-shaded triangles from quads (4 corners each). facing(quad) gives a point the front
    side must face; the winding is flipped where needed so that the counter-clockwise normal
    (the glTF front face) points towards it."""
    positions, normals, indices = [], [], []
    for q in quads:
        n = normalize(cross(sub(q[1], q[0]), sub(q[2], q[0])))
        centre = [sum(c[i] for c in q) / 4 for i in range(3)]
        if dot(n, sub(facing(q), centre)) < 0:
            q = [q[0], q[3], q[2], q[1]]
            n = [-n[0], -n[1], -n[2]]
        base = len(positions)
        positions += q
        normals += [n] * 4
        indices += [base, base + 1, base + 2, base, base + 2, base + 3]
    return positions, normals, indices


def uv_sphere(radius, segments, rings, inward=False):
    """Indexed UV sphere: smooth normals, poles duplicated per segment for the uvs."""
    positions, normals, uvs, indices = [], [], [], []
    for r in range(rings + 1):
        theta = math.pi * r / rings
        for s in range(segments + 1):
            phi = 2 * math.pi * s / segments
            n = [math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi)]
            positions.append([radius * c for c in n])
            normals.append([-c for c in n] if inward else n)
            uvs.append([s / segments, r / rings])
    for r in range(rings):
        for s in range(segments):
            a = r * (segments + 1) + s
            b = a + segments + 1
            # Counter-clockwise seen from outside; reversed for an inward-facing sphere.
            tris = [(a, b, a + 1), (a + 1, b, b + 1)]
            if r == 0:
                tris = tris[1:]  # the top ring's first triangle has two pole vertices
            elif r == rings - 1:
                tris = tris[:1]
            for t in tris:
                indices += [t[0], t[2], t[1]] if inward else list(t)
    return positions, normals, uvs, indices


def lambert(name, rgb, **extra):
    """A Lambertian material: KHR_materials_specular specularFactor 0 leaves only the diffuse
    lobe of the glTF BRDF."""
    m = {'name': name,
         'pbrMetallicRoughness': {'baseColorFactor': list(rgb) + [1.0], 'metallicFactor': 0.0,
                                  'roughnessFactor': 1.0},
         'extensions': {'KHR_materials_specular': {'specularFactor': 0.0}}}
    m.update(extra)
    return m


def cornell_box(path):
    """The Cornell box as measured at Cornell (www.graphics.cornell.edu/online/box/data.html),
    millimetres scaled to metres, with its reflectances approximated in linear RGB."""
    g = Gltf()
    g.extensions |= {'KHR_materials_specular', 'KHR_materials_emissive_strength'}
    mm = 0.001
    P = lambda *v: [c * mm for c in v]
    white = g.material(**lambert('white', (0.725, 0.71, 0.68)))
    red = g.material(**lambert('red', (0.63, 0.065, 0.05)))
    green = g.material(**lambert('green', (0.14, 0.45, 0.091)))
    # Radiance (17, 12, 4) as in the Mitsuba/pbrt Cornell box: factor normalised to its
    # largest channel, times KHR_materials_emissive_strength.
    light = g.material(**lambert('light', (0.0, 0.0, 0.0),
                                 emissiveFactor=[1.0, 12 / 17, 4 / 17],
                                 extensions={'KHR_materials_specular': {'specularFactor': 0.0},
                                             'KHR_materials_emissive_strength':
                                                 {'emissiveStrength': 17.0}}))
    inside = lambda q: P(278.0, 274.4, 279.6)
    walls = {
        'floor': ([P(552.8, 0, 0), P(0, 0, 0), P(0, 0, 559.2), P(549.6, 0, 559.2)], white),
        'ceiling': ([P(556, 548.8, 0), P(556, 548.8, 559.2), P(0, 548.8, 559.2),
                     P(0, 548.8, 0)], white),
        'back_wall': ([P(549.6, 0, 559.2), P(0, 0, 559.2), P(0, 548.8, 559.2),
                       P(556, 548.8, 559.2)], white),
        'right_wall': ([P(0, 0, 559.2), P(0, 0, 0), P(0, 548.8, 0), P(0, 548.8, 559.2)], green),
        'left_wall': ([P(552.8, 0, 0), P(549.6, 0, 559.2), P(556, 548.8, 559.2),
                       P(556, 548.8, 0)], red),
    }
    for name, (quad, mat) in walls.items():
        pos, nrm, idx = quads_mesh([quad], inside)
        g.node(name=name, mesh=g.mesh(name, pos, nrm, idx, mat))

    def block(name, top_y, corners):
        quads = [[P(x, top_y, z) for x, z in corners]]
        for i in range(4):
            (x0, z0), (x1, z1) = corners[i], corners[(i + 1) % 4]
            quads.append([P(x0, 0, z0), P(x0, top_y, z0), P(x1, top_y, z1), P(x1, 0, z1)])
        cx = sum(x for x, _ in corners) / 4
        cz = sum(z for _, z in corners) / 4
        centre = P(cx, top_y / 2, cz)
        # Faces point away from the block's centre: the mirror of it through each face.
        outward = lambda q: [2 * sum(c[i] for c in q) / 4 - centre[i] for i in range(3)]
        pos, nrm, idx = quads_mesh(quads, outward)
        g.node(name=name, mesh=g.mesh(name, pos, nrm, idx, white))

    block('short_block', 165.0, [(130, 65), (82, 225), (240, 272), (290, 114)])
    block('tall_block', 330.0, [(423, 247), (265, 296), (314, 456), (472, 406)])
    # The light 0.1 mm below the ceiling (the measured 548.8 would make it coplanar with the
    # ceiling, and which of the two is hit would be a rounding accident), facing down.
    y = 548.7
    pos, nrm, idx = quads_mesh([[P(343, y, 227), P(343, y, 332), P(213, y, 332), P(213, y, 227)]],
                               lambda q: P(278, 0, 279.5))
    g.node(name='light', mesh=g.mesh('light', pos, nrm, idx, light))
    # Camera at (278, 273, -800) mm looking along +z: a glTF camera looks down its -z, so it
    # is turned 180° about y. 35 mm lens on a 25 mm film: yfov = 2·atan(12.5 / 35).
    cam = g.camera({'name': 'cornell', 'type': 'perspective',
                    'perspective': {'yfov': 2 * math.atan(12.5 / 35), 'aspectRatio': 1.0,
                                    'znear': 0.01}})
    g.node(name='camera', camera=cam, translation=P(278, 273, -800), rotation=[0.0, 1.0, 0.0, 0.0])
    g.write(path)


def furnace(path):
    """White-furnace test: an inward-facing emissive sphere of radiance 1 (black, so it
    reflects nothing) around a Lambertian sphere of albedo 0.5. The inner sphere is convex
    and sees only the outer one, so its radiance is exactly 0.5 · 1; every pixel that misses
    it sees the outer sphere, radiance 1."""
    g = Gltf()
    g.extensions |= {'KHR_materials_specular'}
    outer = g.material(**lambert('emitter', (0.0, 0.0, 0.0), emissiveFactor=[1.0, 1.0, 1.0]))
    inner = g.material(**lambert('albedo_0.5', (0.5, 0.5, 0.5)))
    pos, nrm, _, idx = uv_sphere(10.0, 32, 16, inward=True)
    g.node(name='emitter', mesh=g.mesh('emitter', pos, nrm, idx, outer))
    pos, nrm, _, idx = uv_sphere(1.0, 32, 16)
    g.node(name='sphere', mesh=g.mesh('sphere', pos, nrm, idx, inner))
    cam = g.camera({'name': 'inside', 'type': 'perspective',
                    'perspective': {'yfov': math.radians(45.0), 'aspectRatio': 1.0,
                                    'znear': 0.01}})
    g.node(name='camera', camera=cam, translation=[0.0, 0.0, 4.0])
    g.write(path)


def materials(path):
    """Spheres over roughness (columns) and metallic (rows), a textured box, an alpha-masked
    quad, a KHR_materials_specular quad, an emissive sphere, and punctual lights."""
    g = Gltf()
    g.extensions |= {'KHR_materials_specular', 'KHR_materials_emissive_strength',
                     'KHR_lights_punctual'}
    spos, snrm, suv, sidx = uv_sphere(0.4, 32, 16)
    sphere_pos = g.vec_accessor(spos, True)
    sphere_nrm = g.vec_accessor(snrm)
    sphere_idx = g.index_accessor(sidx)
    roughness = [0.05, 0.25, 0.5, 0.75, 1.0]
    for row, metallic in enumerate([0.0, 1.0]):
        for col, r in enumerate(roughness):
            name = 'metal_%g_rough_%g' % (metallic, r)
            mat = g.material(name=name, pbrMetallicRoughness={
                'baseColorFactor': [0.9, 0.6, 0.3, 1.0], 'metallicFactor': metallic,
                'roughnessFactor': r})
            g.doc['meshes'].append({'name': name, 'primitives': [{
                'attributes': {'POSITION': sphere_pos, 'NORMAL': sphere_nrm},
                'indices': sphere_idx, 'material': mat}]})
            g.node(name=name, mesh=len(g.doc['meshes']) - 1,
                   translation=[(col - 2) * 1.0, 0.5 + row * 1.0, 0.0])

    # Ground: one TRIANGLE_STRIP quad (2 triangles converted by the loader).
    ground = g.material(**lambert('ground', (0.5, 0.5, 0.5)))
    s = 6.0
    g.node(name='ground', mesh=g.mesh('ground', [[-s, 0, -s], [-s, 0, s], [s, 0, -s], [s, 0, s]],
                                      [[0, 1, 0]] * 4, None, ground, mode=TRIANGLE_STRIP))

    # Textured box: 8x8 checker, sRGB base colour, NEAREST, REPEAT (uvs run to 2).
    checker = g.png_texture('checker', 8, 8,
                            lambda x, y: (230, 230, 230, 255) if (x + y) % 2 else (40, 90, 200, 255),
                            {'magFilter': NEAREST, 'minFilter': NEAREST,
                             'wrapS': REPEAT, 'wrapT': REPEAT})
    # Metallic-roughness texture (linear): G = roughness ramp, B = metallic stripes.
    mr = g.png_texture('metal_rough', 4, 4, lambda x, y: (0, 64 * x + 32, 255 * (y % 2), 255),
                       {'magFilter': LINEAR, 'wrapS': MIRRORED_REPEAT, 'wrapT': CLAMP_TO_EDGE})
    boxm = g.material(name='textured', pbrMetallicRoughness={
        'baseColorTexture': {'index': checker}, 'metallicRoughnessTexture': {'index': mr},
        'metallicFactor': 1.0, 'roughnessFactor': 1.0})
    h = 0.4
    box = [[[-h, -h, h], [h, -h, h], [h, h, h], [-h, h, h]],
           [[h, -h, -h], [-h, -h, -h], [-h, h, -h], [h, h, -h]],
           [[h, -h, h], [h, -h, -h], [h, h, -h], [h, h, h]],
           [[-h, -h, -h], [-h, -h, h], [-h, h, h], [-h, h, -h]],
           [[-h, h, h], [h, h, h], [h, h, -h], [-h, h, -h]],
           [[-h, -h, -h], [h, -h, -h], [h, -h, h], [-h, -h, h]]]
    bpos, bnrm, bidx = quads_mesh(box, lambda q: [2 * c for c in
                                                  [sum(v[i] for v in q) / 4 for i in range(3)]])
    buv = [[0, 2], [2, 2], [2, 0], [0, 0]] * 6
    g.node(name='textured_box', mesh=g.mesh('textured_box', bpos, bnrm, bidx, boxm, uvs=buv),
           translation=[-1.5, 0.4, 1.5], rotation=[0.0, math.sin(math.pi / 16), 0.0,
                                                   math.cos(math.pi / 16)])

    # Alpha-masked quad as a TRIANGLE_FAN: a 4x4 texture whose alpha is a checker; cutoff 0.5.
    cut = g.png_texture('cutout', 4, 4,
                        lambda x, y: (255, 255, 255, 255 if (x + y) % 2 else 0),
                        {'magFilter': NEAREST, 'wrapS': CLAMP_TO_EDGE, 'wrapT': CLAMP_TO_EDGE})
    maskm = g.material(name='mask', alphaMode='MASK', alphaCutoff=0.5, doubleSided=True,
                       pbrMetallicRoughness={'baseColorTexture': {'index': cut},
                                             'baseColorFactor': [0.2, 0.8, 0.2, 1.0],
                                             'metallicFactor': 0.0})
    q = 0.5
    g.node(name='mask_quad', mesh=g.mesh('mask_quad', [[-q, 0, 0], [q, 0, 0], [q, 2 * q, 0],
                                                      [-q, 2 * q, 0]],
                                         [[0, 0, 1]] * 4, None, maskm,
                                         uvs=[[0, 1], [1, 1], [1, 0], [0, 0]], mode=TRIANGLE_FAN),
           translation=[0.0, 0.0, 1.5])

    # Dielectric with a tinted specular layer (KHR_materials_specular colour factor).
    specm = g.material(name='specular_tint', pbrMetallicRoughness={
        'baseColorFactor': [0.05, 0.05, 0.05, 1.0], 'metallicFactor': 0.0, 'roughnessFactor': 0.2},
        extensions={'KHR_materials_specular': {'specularFactor': 1.0,
                                               'specularColorFactor': [1.0, 0.5, 0.2]}})
    pos, nrm, idx = quads_mesh([[[-q, 0, 0], [q, 0, 0], [q, 2 * q, 0], [-q, 2 * q, 0]]],
                               lambda quad: [0, 0.5, 1])
    g.node(name='specular_quad', mesh=g.mesh('specular_quad', pos, nrm, idx, specm),
           translation=[1.5, 0.0, 1.5])

    # A small emissive sphere with KHR_materials_emissive_strength.
    emm = g.material(name='glow', emissiveFactor=[1.0, 0.9, 0.7],
                     extensions={'KHR_materials_emissive_strength': {'emissiveStrength': 4.0}},
                     pbrMetallicRoughness={'baseColorFactor': [0.0, 0.0, 0.0, 1.0]})
    g.doc['meshes'].append({'name': 'glow', 'primitives': [{
        'attributes': {'POSITION': sphere_pos, 'NORMAL': sphere_nrm}, 'indices': sphere_idx,
        'material': emm}]})
    g.node(name='glow', mesh=len(g.doc['meshes']) - 1, translation=[0.0, 0.25, 2.5],
           scale=[0.25, 0.25, 0.25])

    # Photometric, as KHR_lights_punctual specifies: 683 lm/W x the radiometric 60 and
    # 40 W/sr and 1.5 W/m^2 the renderer uses (core/scene/light_units.h; exact in double).
    g.doc['extensions'] = {'KHR_lights_punctual': {'lights': [
        {'name': 'key', 'type': 'point', 'color': [1.0, 0.95, 0.9], 'intensity': 60.0 * 683},
        {'name': 'rim', 'type': 'spot', 'color': [0.8, 0.9, 1.0], 'intensity': 40.0 * 683,
         'spot': {'innerConeAngle': 0.3, 'outerConeAngle': 0.5}},
        {'name': 'sun', 'type': 'directional', 'intensity': 1.5 * 683}]}}
    g.node(name='key_light', translation=[2.0, 4.0, 3.0],
           extensions={'KHR_lights_punctual': {'light': 0}})
    # The spot looks down its -z: tilted 60° down about x, from behind the spheres.
    a = math.radians(-60.0) / 2
    g.node(name='rim_light', translation=[0.0, 4.0, -2.5],
           rotation=[math.sin(a), 0.0, 0.0, math.cos(a)],
           extensions={'KHR_lights_punctual': {'light': 1}})
    a = math.radians(-45.0) / 2
    g.node(name='sun', rotation=[math.sin(a), 0.0, 0.0, math.cos(a)],
           extensions={'KHR_lights_punctual': {'light': 2}})

    persp = g.camera({'name': 'front', 'type': 'perspective',
                      'perspective': {'yfov': math.radians(40.0), 'aspectRatio': 4 / 3,
                                      'znear': 0.05, 'zfar': 100.0}})
    ortho = g.camera({'name': 'top', 'type': 'orthographic',
                      'orthographic': {'xmag': 4.0, 'ymag': 3.0, 'znear': 0.1, 'zfar': 20.0}})
    a = math.radians(-12.0) / 2
    g.node(name='front_camera', camera=persp, translation=[0.0, 2.0, 7.5],
           rotation=[math.sin(a), 0.0, 0.0, math.cos(a)])
    a = math.radians(-90.0) / 2
    g.node(name='top_camera', camera=ortho, translation=[0.0, 10.0, 0.0],
           rotation=[math.sin(a), 0.0, 0.0, math.cos(a)])
    g.write(path)


SCENES = {'cornell-box.gltf': cornell_box, 'furnace.gltf': furnace, 'materials.gltf': materials}


def generator_main(doc, scenes):
    """The command line every scene generator shares: `--out DIR` (default: the repository's
    scenes/), then make(DIR/name) for each {name: make} of `scenes`."""
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=doc.split('\n')[0])
    parser.add_argument('--out', default=os.path.join(here, '..', '..', 'scenes'))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for name, make in scenes.items():
        make(os.path.join(args.out, name))


def main():
    generator_main(__doc__, SCENES)


if __name__ == '__main__':
    main()
