#!/usr/bin/env python3
"""Writes scenes/normal-glass.gltf: normal maps and glass, reproducibly.

Usage: gen_normal_glass.py [--out DIR]   (default: the repository's scenes/ folder)

Uses gen_scenes.py's writer (same conventions: one .gltf with data URIs, float32 little
endian, fixed JSON formatting). The scene:
- a floor with a normal map of round bumps and no TANGENT (tripla computes MikkTSpace),
- a back wall with the same normal map, explicit TANGENT and its u mirrored (w = -1),
- a smooth glass sphere (KHR_materials_transmission 1, KHR_materials_ior 1.5,
  KHR_materials_volume thickness 1 with a faint green attenuation: refracting),
- a rough glass sphere (roughness 0.3) without KHR_materials_volume (thin-walled),
- an emissive quad above and a point light; one perspective camera.
tests/unit/scene/scenes_test.cpp regenerates it and compares with the committed file.
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import struct  # noqa: E402

from gen_scenes import ARRAY_BUFFER, FLOAT, LINEAR, REPEAT, Gltf, generator_main, uv_sphere  # noqa: E402

BUMPS = 4        # bumps per side of the normal map
TEXELS = 64      # normal map side, texels
BUMP_RADIUS = 0.4  # of a bump's cell, in cell units


def bump_normal(x, y):
    """Tangent-space normal of a grid of spherical-cap bumps at texel (x, y), encoded as
    glTF wants it (rgb = (n + 1) / 2; +X right, +Y up the image, i.e. towards row 0)."""
    cell = TEXELS / BUMPS
    u = ((x + 0.5) % cell) / cell - 0.5  # in [-0.5, 0.5), right
    w = 0.5 - ((y + 0.5) % cell) / cell  # up the image
    r2 = u * u + w * w
    if r2 >= BUMP_RADIUS ** 2:
        n = (0.0, 0.0, 1.0)
    else:
        h = math.sqrt(BUMP_RADIUS ** 2 - r2)  # the cap's height: gradient (-u, -w) / h
        n = (u / BUMP_RADIUS, w / BUMP_RADIUS, h / BUMP_RADIUS)
    return tuple(int(round((c + 1.0) * 0.5 * 255)) for c in n) + (255,)


def vec4_accessor(g, rows):
    data = b''.join(struct.pack('<ffff', *r) for r in rows)
    g.doc['accessors'].append({'bufferView': g._view(data, ARRAY_BUFFER), 'componentType': FLOAT,
                               'count': len(rows), 'type': 'VEC4'})
    return len(g.doc['accessors']) - 1


def quad(g, name, corners, normal, uvs, material, tangent=None):
    attributes = {'POSITION': g.vec_accessor(corners, True),
                  'NORMAL': g.vec_accessor([normal] * 4),
                  'TEXCOORD_0': g.vec_accessor(uvs)}
    if tangent is not None:
        attributes['TANGENT'] = vec4_accessor(g, [tangent] * 4)
    g.doc['meshes'].append({'name': name, 'primitives': [{
        'attributes': attributes, 'indices': g.index_accessor([0, 1, 2, 0, 2, 3]),
        'material': material}]})
    return len(g.doc['meshes']) - 1


def normal_glass(path):
    g = Gltf()
    g.doc['asset']['generator'] = 'tripla tools/gen_scenes/gen_normal_glass.py'
    g.extensions |= {'KHR_materials_transmission', 'KHR_materials_ior', 'KHR_materials_volume',
                     'KHR_materials_emissive_strength', 'KHR_lights_punctual'}
    bumps = g.png_texture('bumps', TEXELS, TEXELS, bump_normal,
                          {'magFilter': LINEAR, 'wrapS': REPEAT, 'wrapT': REPEAT})
    floor_m = g.material(name='bumpy_floor', normalTexture={'index': bumps, 'scale': 1.0},
                         pbrMetallicRoughness={'baseColorFactor': [0.6, 0.6, 0.6, 1.0],
                                               'metallicFactor': 0.0, 'roughnessFactor': 0.5})
    wall_m = g.material(name='bumpy_wall', normalTexture={'index': bumps, 'scale': 0.7},
                        pbrMetallicRoughness={'baseColorFactor': [0.7, 0.45, 0.3, 1.0],
                                              'metallicFactor': 1.0, 'roughnessFactor': 0.35})
    glass_m = g.material(name='glass', pbrMetallicRoughness={
        'baseColorFactor': [1.0, 1.0, 1.0, 1.0], 'metallicFactor': 0.0, 'roughnessFactor': 0.0},
        extensions={'KHR_materials_transmission': {'transmissionFactor': 1.0},
                    'KHR_materials_ior': {'ior': 1.5},
                    'KHR_materials_volume': {'thicknessFactor': 1.0, 'attenuationDistance': 2.0,
                                             'attenuationColor': [0.8, 1.0, 0.85]}})
    frosted_m = g.material(name='frosted_thin', pbrMetallicRoughness={
        'baseColorFactor': [0.9, 0.95, 1.0, 1.0], 'metallicFactor': 0.0, 'roughnessFactor': 0.3},
        extensions={'KHR_materials_transmission': {'transmissionFactor': 1.0},
                    'KHR_materials_ior': {'ior': 1.5}})
    light_m = g.material(name='light', emissiveFactor=[1.0, 0.95, 0.85],
                         extensions={'KHR_materials_emissive_strength': {'emissiveStrength': 6.0}},
                         pbrMetallicRoughness={'baseColorFactor': [0.0, 0.0, 0.0, 1.0]})

    s = 3.0  # floor half-size; the bump map repeats 3 times across it
    g.node(name='floor', mesh=quad(g, 'floor', [[-s, 0, s], [s, 0, s], [s, 0, -s], [-s, 0, -s]],
                                   [0, 1, 0], [[0, 3], [3, 3], [3, 0], [0, 0]], floor_m))
    # The wall's u runs right to left (mirrored): its TANGENT is -x with w = -1, so the
    # bitangent cross(n, t) w = +y is still up the image.
    g.node(name='back_wall', mesh=quad(g, 'back_wall', [[-s, 0, -s], [s, 0, -s], [s, 2 * s, -s],
                                                       [-s, 2 * s, -s]],
                                       [0, 0, 1], [[3, 3], [0, 3], [0, 0], [3, 0]], wall_m,
                                       tangent=[-1.0, 0.0, 0.0, -1.0]))
    pos, nrm, uvs, idx = uv_sphere(1.0, 48, 24)
    sphere = {'POSITION': g.vec_accessor(pos, True), 'NORMAL': g.vec_accessor(nrm)}
    sphere_idx = g.index_accessor(idx)
    for name, material, t, r in (('glass_sphere', glass_m, [-0.9, 0.8, 0.4], 0.8),
                                 ('frosted_sphere', frosted_m, [1.1, 0.55, 0.9], 0.55)):
        g.doc['meshes'].append({'name': name, 'primitives': [{
            'attributes': sphere, 'indices': sphere_idx, 'material': material}]})
        g.node(name=name, mesh=len(g.doc['meshes']) - 1, translation=t, scale=[r, r, r])
    y = 4.0
    g.node(name='light', mesh=quad(g, 'light', [[-1, y, -1], [1, y, -1], [1, y, 1], [-1, y, 1]],
                                   [0, -1, 0], [[0, 0], [1, 0], [1, 1], [0, 1]], light_m))
    g.doc['extensions'] = {'KHR_lights_punctual': {'lights': [
        {'name': 'key', 'type': 'point', 'color': [1.0, 0.9, 0.8], 'intensity': 25.0}]}}
    g.node(name='key_light', translation=[2.5, 3.0, 3.0],
           extensions={'KHR_lights_punctual': {'light': 0}})
    cam = g.camera({'name': 'front', 'type': 'perspective',
                    'perspective': {'yfov': math.radians(45.0), 'aspectRatio': 4 / 3,
                                    'znear': 0.05, 'zfar': 100.0}})
    a = math.radians(-20.0) / 2
    g.node(name='camera', camera=cam, translation=[0.0, 2.6, 5.2],
           rotation=[math.sin(a), 0.0, 0.0, math.cos(a)])
    g.write(path)


def main():
    generator_main(__doc__, {'normal-glass.gltf': normal_glass})


if __name__ == '__main__':
    main()
