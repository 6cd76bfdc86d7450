#!/usr/bin/env python3
"""Writes scenes/instanced.gltf: meshes drawn by several nodes, reproducibly.

Usage: gen_instanced.py [--out DIR]   (default: the repository's scenes/ folder)

Uses gen_scenes.py's writer (same conventions: one .gltf with data URIs, float32 little
endian, fixed JSON formatting). The scene, lit by two emissive quads (one mesh drawn by two
nodes: emissive meshes stay flattened, core/scene/instances.h's rule) and a point light:
- a floor and a back wall, one node each (flattened);
- a smooth, glossy UV sphere drawn by six nodes: translated, rotated, non-uniformly
  scaled (0.6, 1.2, 0.6), mirrored (scale -1 in x), scaled by 0.5;
- a block of two primitives (a red top, white sides: materials per primitive) drawn by
  four nodes, one of them mirrored, two below a rotated parent node (transform chains).
`tripla --instancing auto` stores the sphere and the block once each (2 prototypes, 10
instances); `--instancing off` copies them per node. tests/unit/render/instancing_test.cpp
renders both and compares; tests/unit/scene/scenes_test.cpp regenerates the file.
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from gen_scenes import Gltf, generator_main, lambert, quads_mesh, uv_sphere  # noqa: E402


def quaternion(axis, degrees):
    """Unit quaternion (x, y, z, w) of a rotation by `degrees` about the unit `axis`."""
    h = math.radians(degrees) / 2
    s = math.sin(h)
    return [axis[0] * s, axis[1] * s, axis[2] * s, math.cos(h)]


def instanced(path):
    g = Gltf()
    g.extensions |= {'KHR_materials_specular', 'KHR_lights_punctual'}
    white = g.material(**lambert('white', (0.73, 0.73, 0.73)))
    red = g.material(**lambert('red', (0.65, 0.08, 0.05)))
    glossy = g.material(name='glossy', pbrMetallicRoughness={
        'baseColorFactor': [0.2, 0.35, 0.8, 1.0], 'metallicFactor': 0.0, 'roughnessFactor': 0.3})
    light = g.material(**lambert('light', (0.0, 0.0, 0.0), emissiveFactor=[1.0, 0.9, 0.8]))

    pos, nrm, idx = quads_mesh([[[-3, 0, -3], [3, 0, -3], [3, 0, 3], [-3, 0, 3]]], lambda q: [0, 1, 0])
    g.node(name='floor', mesh=g.mesh('floor', pos, nrm, idx, white))
    pos, nrm, idx = quads_mesh([[[-3, 0, -3], [3, 0, -3], [3, 3, -3], [-3, 3, -3]]], lambda q: [0, 1, 0])
    g.node(name='back_wall', mesh=g.mesh('back_wall', pos, nrm, idx, white))

    # One emissive quad mesh, facing down, drawn twice.
    pos, nrm, idx = quads_mesh([[[-0.5, 0, -0.5], [0.5, 0, -0.5], [0.5, 0, 0.5], [-0.5, 0, 0.5]]],
                               lambda q: [0, -1, 0])
    lamp = g.mesh('lamp', pos, nrm, idx, light)
    g.node(name='lamp_left', mesh=lamp, translation=[-1.2, 2.9, 0.0])
    g.node(name='lamp_right', mesh=lamp, translation=[1.2, 2.9, 0.5])

    pos, nrm, _, idx = uv_sphere(0.4, 24, 12)
    sphere = g.mesh('sphere', pos, nrm, idx, glossy)
    g.node(name='sphere_plain', mesh=sphere, translation=[-2.0, 0.4, -1.5])
    g.node(name='sphere_rotated', mesh=sphere, translation=[-1.0, 0.4, -1.5],
           rotation=quaternion([0.0, 0.6, 0.8], 70.0))
    g.node(name='sphere_squashed', mesh=sphere, translation=[0.0, 0.48, -1.5], scale=[0.6, 1.2, 0.6])
    g.node(name='sphere_mirrored', mesh=sphere, translation=[1.0, 0.4, -1.5], scale=[-1.0, 1.0, 1.0])
    g.node(name='sphere_small', mesh=sphere, translation=[2.0, 0.2, -1.5], scale=[0.5, 0.5, 0.5])
    g.node(name='sphere_high', mesh=sphere, translation=[0.5, 1.6, -2.2])

    # The block: a red top and white sides, two primitives of one mesh.
    top = [[[-0.3, 0.5, -0.3], [0.3, 0.5, -0.3], [0.3, 0.5, 0.3], [-0.3, 0.5, 0.3]]]
    sides = []
    corners = [(-0.3, -0.3), (0.3, -0.3), (0.3, 0.3), (-0.3, 0.3)]
    for i in range(4):
        (x0, z0), (x1, z1) = corners[i], corners[(i + 1) % 4]
        sides.append([[x0, 0, z0], [x1, 0, z1], [x1, 0.5, z1], [x0, 0.5, z0]])
    outward = lambda q: [2 * sum(c[i] for c in q) / 4 - (0, 0.25, 0)[i] for i in range(3)]
    pos, nrm, idx = quads_mesh(top, outward)
    block = g.mesh('block', pos, nrm, idx, red)
    pos, nrm, idx = quads_mesh(sides, outward)
    side_mesh = g.mesh('block_sides', pos, nrm, idx, white)
    g.doc['meshes'][block]['primitives'] += g.doc['meshes'][side_mesh]['primitives']
    g.doc['meshes'].pop(side_mesh)
    g.node(name='block_a', mesh=block, translation=[-1.5, 0.0, 0.8], rotation=quaternion([0, 1, 0], 20.0))
    g.node(name='block_mirrored', mesh=block, translation=[-0.4, 0.0, 0.9], scale=[1.0, 1.4, -1.0],
           rotation=quaternion([0, 1, 0], -35.0))
    # Two blocks below a rotated, scaled parent: world = parent x child.
    g.doc['nodes'].append({'name': 'block_child_0', 'mesh': block, 'translation': [0.6, 0.0, 0.0]})
    child0 = len(g.doc['nodes']) - 1
    g.doc['nodes'].append({'name': 'block_child_1', 'mesh': block, 'translation': [-0.6, 0.0, 0.2],
                           'scale': [0.7, 0.7, 0.7]})
    child1 = len(g.doc['nodes']) - 1
    g.node(name='block_group', translation=[1.3, 0.0, 0.9], rotation=quaternion([0, 1, 0], 45.0),
           scale=[1.1, 1.1, 1.1], children=[child0, child1])

    g.doc['extensions'] = {'KHR_lights_punctual': {'lights': [
        {'name': 'fill', 'type': 'point', 'color': [1.0, 1.0, 1.0], 'intensity': 1500.0}]}}
    g.node(name='fill_light', translation=[0.0, 2.5, 2.5], extensions={'KHR_lights_punctual': {'light': 0}})
    cam = g.camera({'name': 'front', 'type': 'perspective',
                    'perspective': {'yfov': math.radians(50.0), 'aspectRatio': 4 / 3, 'znear': 0.01}})
    g.node(name='camera', camera=cam, translation=[0.0, 1.4, 4.6],
           rotation=quaternion([1.0, 0.0, 0.0], -12.0))
    g.write(path)


def main():
    generator_main(__doc__, {'instanced.gltf': instanced})


if __name__ == '__main__':
    main()
