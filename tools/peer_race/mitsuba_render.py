#!/usr/bin/env python3
"""Renders a Mitsuba 3 scene (scalar_rgb, or --variant llvm_ad_rgb) and prints its load and
render seconds as JSON.

Run with the race's venv python (tools/peer_race/race.py, race_table.py). The thread count is
drjit's pool (Mitsuba's own -t); the render is Mitsuba's path integrator as the XML
configures it. llvm_ad_rgb needs DRJIT_LIBLLVM_PATH and LD_LIBRARY_PATH (setup_venv.sh
prints them). Its kernels run asynchronously, so the render time ends after dr.sync_thread():
without it, mi.render returns before the work is done and the time is the launch's alone.

usage: mitsuba_render.py SCENE.xml OUT.exr --spp N --seed S --threads T [--variant V]
"""
import argparse
import json
import time

import drjit as dr
import mitsuba as mi


def main():
    p = argparse.ArgumentParser()
    p.add_argument('scene')
    p.add_argument('out')
    p.add_argument('--spp', type=int, required=True)
    p.add_argument('--seed', type=int, default=0)
    p.add_argument('--threads', type=int, default=0)
    p.add_argument('--variant', default='scalar_rgb')
    a = p.parse_args()
    mi.set_variant(a.variant)
    if a.threads:
        dr.set_thread_count(a.threads)
    t0 = time.perf_counter()
    scene = mi.load_file(a.scene, spp=str(a.spp), seed=str(a.seed))
    t1 = time.perf_counter()
    image = mi.render(scene, seed=a.seed, spp=a.spp)
    dr.eval(image)
    dr.sync_thread()
    t2 = time.perf_counter()
    mi.util.write_bitmap(a.out, image)
    print(json.dumps({'load_s': t1 - t0, 'render_s': t2 - t1, 'threads': dr.thread_count(), 'variant': a.variant}))


if __name__ == '__main__':
    main()
