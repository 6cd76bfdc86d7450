#!/usr/bin/env python3
"""Peer check of tripla's environment lighting (--env FILE) against Mitsuba 3's `envmap`
emitter on the same latitude-longitude map and scene: a benchmark, not a CI test.

1. tripla_gen_env writes the sun-and-sky map (float32 EXR); compose_scene.py makes the scene
   (a fetched mesh, white Lambertian, on a grey ground, no area light: the map is the only
   light); gltf_to_mitsuba.py converts it with an `envmap` emitter whose to_world turns it
   about +Y by --rotate degrees, the same turn as tripla's --env-rotate.
2. Mitsuba interpolates its map bilinearly, tripla reads each texel as constant: Mitsuba gets
   a copy of the map upsampled --upsample times by repeating texels, so the two radiance
   functions differ only within 1 / (2 x upsample) of a texel's edge.
3. Mitsuba renders a reference at --ref-spp (seed 1); both render at --spp (seed 0). They
   agree within noise when every channel's image mean is within --mean-tolerance of the
   reference's and tripla's 8x8-block relMSE against it is at most --block-factor x
   Mitsuba's (race.py's criterion). Writes JSON with the commands, machine and revision.

usage: env_peer.py --tripla T --image-diff D --gen-env G --python VENV/bin/python
       --mesh scenes/fetched/armadillo.glb [--width 256 --height 192 --spp 64 --ref-spp 256
       --rotate 30 --scale 1 --upsample 4 --max-depth 4 --work-dir build/env_peer]
"""
import argparse
import json
import os
import shlex
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from race import cpu_name, diff, git_revision, run  # noqa: E402

UPSAMPLE = """
import sys, numpy as np, mitsuba as mi
mi.set_variant('scalar_rgb')
src, dst, k = sys.argv[1], sys.argv[2], int(sys.argv[3])
a = np.array(mi.Bitmap(src), dtype=np.float32)
mi.Bitmap(np.repeat(np.repeat(a, k, axis=0), k, axis=1)).write(dst)
"""


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--tripla', required=True)
    p.add_argument('--image-diff', required=True)
    p.add_argument('--gen-env', required=True, help='tripla_gen_env')
    p.add_argument('--python', required=True, help="the venv's python with mitsuba (setup_venv.sh)")
    p.add_argument('--mesh', required=True)
    p.add_argument('--width', type=int, default=256)
    p.add_argument('--height', type=int, default=192)
    p.add_argument('--spp', type=int, default=64)
    p.add_argument('--ref-spp', type=int, default=256)
    p.add_argument('--max-depth', type=int, default=4)
    p.add_argument('--rotate', type=float, default=30.0)
    p.add_argument('--scale', type=float, default=1.0)
    p.add_argument('--upsample', type=int, default=4)
    p.add_argument('--threads', type=int, default=2)
    p.add_argument('--mean-tolerance', type=float, default=0.01)
    p.add_argument('--block-factor', type=float, default=2.0)
    p.add_argument('--work-dir', default='build/env_peer')
    a = p.parse_args()
    d = a.work_dir
    os.makedirs(d, exist_ok=True)
    sky, sky_mitsuba, scene = os.path.join(d, 'sky.exr'), os.path.join(d, 'sky_mitsuba.exr'), os.path.join(d, 'scene.gltf')
    run([a.gen_env, '-o', sky, '-f'])
    run([sys.executable, os.path.join(HERE, 'compose_scene.py'), a.mesh, scene, '--aspect', str(a.width / a.height),
         '--no-area-light'])
    run([a.python, '-c', UPSAMPLE, sky, sky_mitsuba, str(a.upsample)])
    xml_dir = os.path.join(d, 'mitsuba')
    run([sys.executable, os.path.join(HERE, 'gltf_to_mitsuba.py'), scene, xml_dir, '--width', str(a.width),
         '--height', str(a.height), '--spp', str(a.spp), '--max-depth', str(a.max_depth), '--env-map', sky_mitsuba,
         '--env-scale', str(a.scale), '--env-rotate', str(a.rotate)])

    def mitsuba(spp, seed, out):
        cmd = [a.python, os.path.join(HERE, 'mitsuba_render.py'), os.path.join(xml_dir, 'scene.xml'), out, '--spp',
               str(spp), '--seed', str(seed), '--threads', str(a.threads)]
        p_, wall = run(cmd)
        return {'command': shlex.join(cmd), 'wall_s': wall, **json.loads(p_.stdout.strip().splitlines()[-1])}

    ref, m_img, t_img = (os.path.join(d, n) for n in ('mitsuba_ref.exr', 'mitsuba.exr', 'tripla.exr'))
    print(f'Mitsuba reference at {a.ref_spp} spp ...', flush=True)
    ref_run = mitsuba(a.ref_spp, 1, ref)
    m_run = mitsuba(a.spp, 0, m_img)
    t_cmd = [a.tripla, scene, '--env', sky, '--env-rotate', str(a.rotate), '--env-scale', str(a.scale), '--spp',
             str(a.spp), '--seed', '0', '--width', str(a.width), '--height', str(a.height), '--max-depth',
             str(a.max_depth), '--threads', str(a.threads), '-o', t_img, '--force', '--report', t_img + '.json']
    _, t_wall = run(t_cmd)
    with open(t_img + '.json') as f:
        report = json.load(f)
    t_err, m_err = diff(a.image_diff, t_img, ref), diff(a.image_diff, m_img, ref)
    agree = (all(abs(v - 1) <= a.mean_tolerance for v in t_err['mean_ratio'].values())
             and t_err['block_rel_mse'] <= a.block_factor * m_err['block_rel_mse'])
    mitsuba_version = subprocess.run([a.python, '-c', 'import mitsuba; print(mitsuba.__version__)'],
                                     capture_output=True, text=True).stdout.strip()
    result = {
        'meta': {'command': shlex.join([os.path.relpath(sys.argv[0])] + sys.argv[1:]), 'git': git_revision(),
                 'machine': f'{cpu_name()}, {os.cpu_count()} hardware threads', 'mitsuba': mitsuba_version,
                 'date_utc': time.strftime('%Y-%m-%d %H:%M', time.gmtime())},
        'mesh': a.mesh, 'width': a.width, 'height': a.height, 'spp': a.spp, 'ref_spp': a.ref_spp,
        'rotate_deg': a.rotate, 'scale': a.scale, 'upsample_for_mitsuba': a.upsample,
        'tripla_error': t_err, 'mitsuba_error': m_err, 'agree_within_noise': agree,
        'tripla': {'command': shlex.join(t_cmd), 'wall_s': t_wall, 'environment': report.get('environment')},
        'mitsuba': m_run, 'mitsuba_reference': ref_run}
    with open(os.path.join(d, 'env_peer.json'), 'w') as f:
        json.dump(result, f, indent=2)
    print(json.dumps({k: result[k] for k in ('tripla_error', 'mitsuba_error', 'agree_within_noise')}, indent=2))
    print(f'{d}/env_peer.json: {"agree" if agree else "DO NOT agree"} within noise')
    return 0 if agree else 1


if __name__ == '__main__':
    sys.exit(main())
