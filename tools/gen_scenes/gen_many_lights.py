#!/usr/bin/env python3
"""Writes scenes/many-lights.gltf: a room lit by 160 small emitters, reproducibly.

Usage: gen_many_lights.py [--out DIR]   (default: the repository's scenes/ folder)

Uses gen_scenes.py's writer (same conventions: one .gltf with data URIs, float32 little
endian, fixed JSON formatting). The scene is where picking a light by power alone fails:
most emitters are small, far from most points, or face away from them.
- a 4 x 2.5 x 4 m room, open toward the camera: white floor, ceiling and back wall, a red
  left and a green right wall, two white blocks and a white sphere;
- 64 ceiling tiles (10 cm quads in an 8 x 8 grid, facing down), 48 wall sconces (8 x 8 cm,
  on the three walls, facing into the room) and 48 floor lamps (6 cm, tilted up toward
  random directions), each one-sided, with a colour from a palette of six and an
  emissive strength spread log-uniformly over 1.5 decades: 160 quads, 320 triangles;
- one perspective camera in the open side.
The randomness is a fixed linear congruential generator, so the file depends only on this
script. tests/unit/scene/scenes_test.cpp regenerates it and compares with the committed file.
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from gen_scenes import Gltf, cross, generator_main, lambert, normalize, quads_mesh, sub, uv_sphere  # noqa: E402

W, H, D = 4.0, 2.5, 4.0  # room: x in [-W/2, W/2], y in [0, H], z in [0, D] (back wall at z = D)
PALETTE = [(1.0, 0.85, 0.6), (0.6, 0.75, 1.0), (1.0, 0.4, 0.3), (0.5, 1.0, 0.55), (1.0, 1.0, 1.0),
           (0.9, 0.55, 1.0)]


class Lcg:
    """Numerical Recipes' 32-bit LCG: the same numbers on every Python."""

    def __init__(self, seed):
        self.state = seed

    def uniform(self, lo=0.0, hi=1.0):
        self.state = (1664525 * self.state + 1013904223) % (1 << 32)
        return lo + (hi - lo) * self.state / float(1 << 32)


def square(centre, normal, half):
    """A square of half side `half` centred at `centre` facing `normal`."""
    helper = [0.0, 1.0, 0.0] if abs(normal[1]) < 0.9 else [1.0, 0.0, 0.0]
    t = normalize(cross(helper, normal))
    b = cross(normal, t)
    return [[centre[i] + half * (sx * t[i] + sy * b[i]) for i in range(3)]
            for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]


def many_lights(path):
    g = Gltf()
    g.extensions |= {'KHR_materials_specular', 'KHR_materials_emissive_strength'}
    rng = Lcg(2026)
    white = g.material(**lambert('white', (0.73, 0.71, 0.68)))
    red = g.material(**lambert('red', (0.63, 0.065, 0.05)))
    green = g.material(**lambert('green', (0.14, 0.45, 0.091)))
    centre = [0.0, H / 2, D / 2]
    inside = lambda q: centre
    walls = {
        'floor': ([[-W / 2, 0, 0], [W / 2, 0, 0], [W / 2, 0, D], [-W / 2, 0, D]], white),
        'ceiling': ([[-W / 2, H, 0], [W / 2, H, 0], [W / 2, H, D], [-W / 2, H, D]], white),
        'back_wall': ([[-W / 2, 0, D], [W / 2, 0, D], [W / 2, H, D], [-W / 2, H, D]], white),
        'left_wall': ([[-W / 2, 0, 0], [-W / 2, 0, D], [-W / 2, H, D], [-W / 2, H, 0]], red),
        'right_wall': ([[W / 2, 0, 0], [W / 2, 0, D], [W / 2, H, D], [W / 2, H, 0]], green),
    }
    for name, (quad, mat) in walls.items():
        pos, nrm, idx = quads_mesh([quad], inside)
        g.node(name=name, mesh=g.mesh(name, pos, nrm, idx, mat))

    def block(name, x0, z0, x1, z1, top):
        quads = [[[x0, top, z0], [x1, top, z0], [x1, top, z1], [x0, top, z1]],
                 [[x0, 0, z0], [x1, 0, z0], [x1, top, z0], [x0, top, z0]],
                 [[x0, 0, z1], [x1, 0, z1], [x1, top, z1], [x0, top, z1]],
                 [[x0, 0, z0], [x0, 0, z1], [x0, top, z1], [x0, top, z0]],
                 [[x1, 0, z0], [x1, 0, z1], [x1, top, z1], [x1, top, z0]]]
        c = [(x0 + x1) / 2, top / 2, (z0 + z1) / 2]
        outward = lambda q: [2 * sum(p[i] for p in q) / 4 - c[i] for i in range(3)]
        pos, nrm, idx = quads_mesh(quads, outward)
        g.node(name=name, mesh=g.mesh(name, pos, nrm, idx, white))

    block('tall_block', -1.3, 2.3, -0.5, 3.1, 1.4)
    block('low_block', 0.4, 1.2, 1.2, 2.0, 0.5)
    pos, nrm, _, idx = uv_sphere(0.45, 32, 16)
    pos = [[p[0] + 0.9, p[1] + 0.45, p[2] + 3.0] for p in pos]
    g.node(name='sphere', mesh=g.mesh('sphere', pos, nrm, idx, white))

    # The emitters: one material each (colour x strength), one mesh per group.
    def emitter(name):
        colour = PALETTE[int(rng.uniform() * len(PALETTE)) % len(PALETTE)]
        strength = 10 ** rng.uniform(0.5, 2.0)
        return g.material(**lambert(name, (0.0, 0.0, 0.0), emissiveFactor=list(colour),
                                    extensions={'KHR_materials_specular': {'specularFactor': 0.0},
                                                'KHR_materials_emissive_strength':
                                                    {'emissiveStrength': round(strength, 3)}}))

    lights = []  # (group, square corners, facing point, material)
    for i in range(8):
        for j in range(8):
            c = [-W / 2 + (i + 0.5) * W / 8, H - 0.001, (j + 0.5) * D / 8]
            lights.append(('ceiling_tiles', square(c, [0, -1, 0], 0.05), [c[0], 0, c[2]]))
    for k in range(48):
        wall = k % 3
        y = rng.uniform(0.3, H - 0.3)
        if wall == 0:  # back wall
            c, n = [rng.uniform(-W / 2 + 0.2, W / 2 - 0.2), y, D - 0.001], [0, 0, -1]
        elif wall == 1:  # left wall
            c, n = [-W / 2 + 0.001, y, rng.uniform(0.3, D - 0.3)], [1, 0, 0]
        else:  # right wall
            c, n = [W / 2 - 0.001, y, rng.uniform(0.3, D - 0.3)], [-1, 0, 0]
        lights.append(('wall_sconces', square(c, n, 0.04), [c[i] + n[i] for i in range(3)]))
    for k in range(48):
        c = [rng.uniform(-W / 2 + 0.2, W / 2 - 0.2), rng.uniform(0.02, 0.5), rng.uniform(0.3, D - 0.3)]
        phi, cos_t = rng.uniform(0.0, 2 * math.pi), rng.uniform(0.3, 1.0)
        sin_t = math.sqrt(1 - cos_t * cos_t)
        n = [sin_t * math.cos(phi), cos_t, sin_t * math.sin(phi)]
        lights.append(('floor_lamps', square(c, n, 0.03), [c[i] + n[i] for i in range(3)]))
    for group in ('ceiling_tiles', 'wall_sconces', 'floor_lamps'):
        for k, (grp, quad, facing) in enumerate(x for x in lights if x[0] == group):
            name = '%s_%02d' % (group, k)
            pos, nrm, idx = quads_mesh([quad], lambda q, f=facing: f)
            g.node(name=name, mesh=g.mesh(name, pos, nrm, idx, emitter(name)))

    # Camera at the open side, 1.25 m up, looking along +z (a glTF camera looks down its -z).
    cam = g.camera({'name': 'room', 'type': 'perspective',
                    'perspective': {'yfov': math.radians(55.0), 'aspectRatio': 4 / 3, 'znear': 0.01}})
    g.node(name='camera', camera=cam, translation=[0.0, 1.25, -2.2], rotation=[0.0, 1.0, 0.0, 0.0])
    g.write(path)


SCENES = {'many-lights.gltf': many_lights}


def main():
    generator_main(__doc__, SCENES)


if __name__ == '__main__':
    main()
