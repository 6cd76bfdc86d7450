#!/usr/bin/env python3
"""Which direction Mitsuba 3's `envmap` emitter shows each part of a latitude-longitude map
in: a 64 x 32 map with one bright 3 x 3 block, evaluated toward +-X, +-Z, -Y and near +Y. Run with the
venv's python (setup_venv.sh). docs/rendering.md, environment lighting: tripla uses the same
convention (render/env_map_light.h), and --env-rotate A is Mitsuba's rotate about +Y by A.

usage: build/peer_race/venv/bin/python tools/peer_race/env_orientation.py
"""
import drjit as dr
import mitsuba as mi
import numpy as np

mi.set_variant('scalar_rgb')
W, H = 64, 32
# Near +Y rather than on it: exactly at the pole Mitsuba's bilinear lookup straddles row 0's edge.
AXES = {'+X': [1, 0, 0], '-X': [-1, 0, 0], '+Z': [0, 0, 1], '-Z': [0, 0, -1],
        'up (+Y, 6 degrees toward +Z)': [0, 0.995, 0.0998], '-Y': [0, -1, 0]}


def envmap(cx, cy, rotate=0.0):
    img = np.zeros((H, W, 3), np.float32)
    img[cy - 1:cy + 2, cx - 1:cx + 2] = 1
    d = {'type': 'envmap', 'bitmap': mi.Bitmap(img)}
    if rotate:
        d['to_world'] = mi.ScalarTransform4f().rotate([0, 1, 0], rotate)
    return mi.load_dict(d)


def seen_toward(env):
    out = {}
    for name, v in AXES.items():
        si = dr.zeros(mi.SurfaceInteraction3f)
        si.wi = -mi.Vector3f(v)  # eval gives the radiance arriving from -wi
        out[name] = round(float(env.eval(si)[0]), 3)
    return [k for k, x in out.items() if x > 0.25]


for label, (cx, cy, rot) in {'block at u = 0 (column 1), equator': (1, 16, 0),
                             'block at u = 1/4, equator': (16, 16, 0),
                             'block at u = 1/2, equator': (32, 16, 0),
                             'block at u = 3/4, equator': (48, 16, 0),
                             'block at rows 1-3, u = 1/2': (32, 2, 0),
                             'block at u = 1/4, rotate 90 about +Y': (16, 16, 90)}.items():
    print(f'{label}: seen toward {", ".join(seen_toward(envmap(cx, cy, rot)))}')
