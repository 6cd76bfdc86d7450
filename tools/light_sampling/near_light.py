#!/usr/bin/env python3
"""Turns compose_scene.py's scene (mesh under a 0.8 x 0.8 light at y = 2) into one with a
large light close to the receiver: the light node scaled by S in x and z (0.8 S wide) and
lowered to height H, its emission strength E.  Usage: near_light.py IN.glb OUT.glb [S] [H] [E]"""
import json, struct, sys
src, dst = sys.argv[1], sys.argv[2]
s = float(sys.argv[3]) if len(sys.argv) > 3 else 2.5
h = float(sys.argv[4]) if len(sys.argv) > 4 else 1.2
e = float(sys.argv[5]) if len(sys.argv) > 5 else 4.0
data = open(src, 'rb').read()
magic, version, total = struct.unpack_from('<III', data, 0)
jlen, jtype = struct.unpack_from('<II', data, 12)
doc = json.loads(data[20:20 + jlen])
rest = data[20 + jlen:]
for n in doc['nodes']:
    if n.get('name') == 'light':
        n['scale'] = [s, 1, s]
        n['translation'] = [0, h - 2, 0]
for m in doc['materials']:
    if m.get('name') == 'light':
        m['extensions']['KHR_materials_emissive_strength']['emissiveStrength'] = e
j = json.dumps(doc).encode()
j += b' ' * (-len(j) % 4)
out = struct.pack('<III', magic, version, 12 + 8 + len(j) + len(rest)) + struct.pack('<II', len(j), jtype) + j + rest
open(dst, 'wb').write(out)
