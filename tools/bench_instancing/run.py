#!/usr/bin/env python3
"""Instancing benchmark: scene data, peak RSS, BVH build time and Mrays/s of
tripla with `--instancing off` (one flattened BVH) and `--instancing auto` (two levels) on
scenes made by make_instances.py. Peak RSS is /usr/bin/time -v's "Maximum resident set
size"; scene data is `tripla --info`'s; build ms and Mrays/s come from the render's
--report JSON. Each render is repeated --runs times (after one untimed warm-up of the
first) and the medians are printed as a markdown table. A flattened scene that does not
fit in the memory limit is refused by tripla's estimate before it loads; the table says so.

With --bench-rays, each instanced case is also traced by `tripla_bench_rays --instances`
(tools/bench_rays: the render's two-level Accel against Embree's instances on the same
RAYS.md ray sets, validated ray by ray against Embree, 1 thread, interleaved rounds): a
second table gives both acceleration structures' bytes and build times, Mrays/s per ray set
and the ratio tripla / Embree (median of the per-round ratios of the one run). Not a test
(timings never are).

usage: run.py TRIPLA OUTDIR [--runs 3] [--spp 4] [--width 320] [--height 240] [--max-memory 4G]
              [--bench-rays TRIPLA_BENCH_RAYS [--bench-runs 5] [--min-agreement F]] [--tables-only]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = [  # name, instances, triangles of the mesh
    ('1 x 3,936', 1, 3936),
    ('500 x 3,936', 500, 3936),
    ('5,000 x 100k', 5000, 100_000),
    ('10,000 x 100k', 10_000, 100_000),
]


def peak_rss_kib(stderr):
    m = re.search(r'Maximum resident set size \(kbytes\): (\d+)', stderr)
    return int(m.group(1)) if m else None


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('tripla')
    p.add_argument('out')
    p.add_argument('--runs', type=int, default=3)
    p.add_argument('--spp', type=int, default=4)
    p.add_argument('--width', type=int, default=320)
    p.add_argument('--height', type=int, default=240)
    p.add_argument('--max-memory', default='4G',
                   help="tripla's --max-memory: a flattened billion-triangle scene is refused by the "
                        "estimate instead of filling a shared machine (default 4G)")
    p.add_argument('--bench-rays', help='tripla_bench_rays: also time the two-level path against '
                                        "Embree's instances (second table)")
    p.add_argument('--bench-runs', type=int, default=5, help='interleaved rounds of tripla_bench_rays (>= 5)')
    p.add_argument('--min-agreement', type=float,
                   help="tripla_bench_rays --min-agreement (its default: 0.9999); a case below it is "
                        'reported as failed validation, without numbers')
    p.add_argument('--tables-only', action='store_true', help="print the tables of OUTDIR's results.json again")
    a = p.parse_args()
    if a.tables_only:
        with open(os.path.join(a.out, 'results.json')) as f:
            j = json.load(f)
        return print_tables(j['render'], j['rays'])
    os.makedirs(a.out, exist_ok=True)
    rows = []
    ray_rows = []
    for name, instances, triangles in CASES:
        scene = os.path.join(a.out, 'inst_%d_%d.glb' % (instances, triangles))
        if not os.path.exists(scene):
            subprocess.run([sys.executable, os.path.join(HERE, 'make_instances.py'), scene,
                            '--instances', str(instances), '--triangles', str(triangles)], check=True)
        for mode in ('off', 'auto'):
            info = subprocess.run([a.tripla, '--info', scene, '--instancing', mode, '--max-memory', a.max_memory],
                                  capture_output=True, text=True)
            m = re.search(r'memory:\s+([\d.]+) MiB scene data', info.stdout)
            scene_mib = float(m.group(1)) if m else None
            runs = []
            refused = None
            for k in range(a.runs + 1):
                report = os.path.join(a.out, 'report.json')
                cmd = ['/usr/bin/time', '-v', a.tripla, scene, '--instancing', mode, '--env', '1,1,1',
                       '--spp', str(a.spp), '--width', str(a.width), '--height', str(a.height),
                       '-o', os.path.join(a.out, 'render.exr'), '--report', report, '-f', '--max-memory', a.max_memory]
                r = subprocess.run(cmd, capture_output=True, text=True)
                if r.returncode != 0:
                    refused = [line for line in r.stderr.splitlines() if line.startswith('tripla:')]
                    refused = refused[0] if refused else 'exit %d' % r.returncode
                    runs.append({'rss': peak_rss_kib(r.stderr)})
                    break
                if k == 0 and a.runs > 1:
                    continue  # warm-up
                with open(report) as f:
                    j = json.load(f)
                runs.append({'rss': peak_rss_kib(r.stderr), 'build_ms': j['time_ms']['build'],
                             'load_ms': j['time_ms']['load'], 'mrays': j['rays']['mrays_per_s']})
            row = {'case': name, 'mode': mode, 'scene_mib': scene_mib,
                   'rss_mib': statistics.median(x['rss'] for x in runs) / 1024.0 if runs[0]['rss'] else None}
            if refused:
                row['refused'] = refused
            else:
                for key in ('build_ms', 'load_ms', 'mrays'):
                    row[key] = statistics.median(x[key] for x in runs)
            rows.append(row)
            print(json.dumps(row), flush=True)
        if a.bench_rays and instances > 1:
            ray_rows.append(bench_rays(a, name, scene))
            print(json.dumps(ray_rows[-1]), flush=True)
    with open(os.path.join(a.out, 'results.json'), 'w') as f:
        json.dump({'render': rows, 'rays': ray_rows}, f, indent=1)
    print_tables(rows, ray_rows)


def refusal(text):
    """tripla's budget message, shortened to where and by how much it stopped."""
    m = re.search(r'instance (\d+)\) needs .* over the memory limit of ([\d.]+ GiB)', text)
    return 'refused by the estimate at node %s (over %s)' % m.groups() if m else text.replace('|', '/')


def print_tables(rows, ray_rows):
    print()
    print('| scene | --instancing | scene data MiB | peak RSS MiB | load ms | build ms | Mrays/s |')
    print('|---|---|---:|---:|---:|---:|---:|')
    for r in rows:
        if 'refused' in r:
            print('| %s | %s | %s | %s | %s | | |' % (
                r['case'], r['mode'], '%.2f' % r['scene_mib'] if r['scene_mib'] else '-',
                '%.0f' % r['rss_mib'] if r['rss_mib'] else '-', refusal(r['refused'])))
        else:
            print('| %s | %s | %.2f | %.0f | %.0f | %.0f | %.2f |' % (
                r['case'], r['mode'], r['scene_mib'], r['rss_mib'], r['load_ms'], r['build_ms'], r['mrays']))
    if ray_rows:
        print_ray_table(ray_rows)


def bench_rays(a, name, scene):
    """One tripla_bench_rays --instances run (planes, 1 thread) on rays it generates."""
    rays = os.path.join(a.out, 'rays_' + os.path.splitext(os.path.basename(scene))[0])
    report = os.path.join(a.out, 'bench_rays.json')
    cmd = [a.bench_rays, '--scene', scene, '--instances', '--gen-rays', rays, '--isect', 'planes',
           '--threads', '1', '--runs', str(a.bench_runs), '--json', report]
    if a.min_agreement is not None:
        cmd += ['--min-agreement', str(a.min_agreement)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 2):
        sys.exit('%s failed:\n%s' % (' '.join(cmd), r.stderr))
    with open(report) as f:
        j = json.load(f)
    t = j['tripla'][0]
    row = {'case': name, 'passed': j['validation']['passed'], 'tripla_bytes': t['bytes'],
           'tripla_build_ms': t['build_ms'], 'embree_bytes': j['embree']['bytes'],
           'embree_build_ms': j['embree']['build_ms'], 'sets': []}
    for s, e in zip(t['sets'], j['embree']['sets']):
        row['sets'].append({'set': s['set'], 'rays': s['rays'], 'tripla': s['st_mrays_per_s'],
                            'embree': e['st_mrays_per_s'], 'ratio': s['st_ratio_vs_embree'],
                            'agreement': s['embree_agreement']['agreement']})
    return row


def print_ray_table(ray_rows):
    print()
    print('| scene | accel MiB tripla / Embree | build ms tripla / Embree | set | rays | '
          'tripla Mrays/s | Embree Mrays/s | tripla / Embree | agree with Embree |')
    print('|---|---:|---:|---|---:|---:|---:|---:|---:|')
    for r in ray_rows:
        if not r['passed']:
            print('| %s | validation failed (see bench_rays.json) | | | | | | | |' % r['case'])
            continue
        for k, s in enumerate(r['sets']):
            head = ('%s | %.2f / %.2f | %.0f / %.0f' % (
                r['case'], r['tripla_bytes'] / 2**20, r['embree_bytes'] / 2**20,
                r['tripla_build_ms'], r['embree_build_ms'])) if k == 0 else ' | | '
            print('| %s | %s | %d | %.2f | %.2f | %.2f | %.4f %% |' % (
                head, s['set'], s['rays'], s['tripla'], s['embree'], s['ratio'], 100 * s['agreement']))


if __name__ == '__main__':
    main()
