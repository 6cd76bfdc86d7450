#!/usr/bin/env python3
"""The batched integrator against the per-path loop at equal spp: alternating runs (path,
batched, path, ...) of the same command, medians of the timing report's render time, and the
batched render's lane utilisation and stream occupancy. A benchmark, never a test.

  python3 tools/bench_integrator/bench.py --tripla build/batched-bench/app/tripla \\
      --scene scenes/cornell-box.gltf:256x256:64 --threads 2 --runs 5
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile


def run(tripla, scene, width, height, spp, threads, integrator, work):
    image = os.path.join(work, f'{integrator}.exr')
    report = os.path.join(work, f'{integrator}.json')
    cmd = [tripla, scene, '-o', image, '-f', '--width', str(width), '--height', str(height), '--spp', str(spp),
           '--threads', str(threads), '--integrator', integrator, '--report', report]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    with open(report) as f:
        r = json.load(f)
    # The process's CPU time (user + system): on a shared machine less disturbed than wall time
    # by other jobs taking the cores, though it includes load and build.
    r['cpu_ms'] = 1e3 * (after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return r


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--tripla', required=True)
    p.add_argument('--scene', action='append', required=True, help='PATH:WxH:SPP')
    p.add_argument('--threads', type=int, default=2)
    p.add_argument('--runs', type=int, default=5)
    a = p.parse_args()
    print('| scene | px | spp | threads | path render ms | batched render ms | batched / path | '
          'path cpu ms | batched cpu ms | batched / path (cpu) | lanes used | stream full |')
    print('|---|---|---|---|---|---|---|---|---|---|---|---|')
    for spec in a.scene:
        path, size, spp = spec.rsplit(':', 2)
        width, height = (int(v) for v in size.split('x'))
        times = {'path': [], 'batched': []}
        cpu = {'path': [], 'batched': []}
        last = None
        with tempfile.TemporaryDirectory() as work:
            for _ in range(a.runs):
                for integrator in ('path', 'batched'):
                    r = run(a.tripla, path, width, height, int(spp), a.threads, integrator, work)
                    if r['integrator']['used'] != integrator:
                        sys.exit(f'{path}: asked for {integrator}, the report says {r["integrator"]}')
                    times[integrator].append(r['time_ms']['render'])
                    cpu[integrator].append(r['cpu_ms'])
                    if integrator == 'batched':
                        last = r['integrator']
        mp, mb = statistics.median(times['path']), statistics.median(times['batched'])
        cp, cb = statistics.median(cpu['path']), statistics.median(cpu['batched'])
        print(f'| {os.path.basename(path)} | {width}x{height} | {spp} | {a.threads} | {mp:.0f} | {mb:.0f} | '
              f'{mb / mp:.3f} | {cp:.0f} | {cb:.0f} | {cb / cp:.3f} | {100 * last["lane_utilisation"]:.1f} % | '
              f'{100 * last["stream_occupancy"]:.1f} % |', flush=True)
        print('<!-- runs: path ' + ' '.join(f'{t:.0f}' for t in times['path']) + '; batched ' +
              ' '.join(f'{t:.0f}' for t in times['batched']) + ' -->', flush=True)


if __name__ == '__main__':
    main()
