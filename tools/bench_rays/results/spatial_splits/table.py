#!/usr/bin/env python3
"""Markdown tables of run.sh's JSON: per mesh, wide8 planes / Embree (1 thread, primary /
diffuse / shadow) with spatial splits off and on, against Embree medium and high, both
repetitions; then the builds (1-thread CPU ms, binary SAH cost, leaf slots, bytes per
triangle).

usage: table.py RESULTS_DIR
"""
import glob
import json
import os
import re
import statistics
import sys


def main():
    d = sys.argv[1]
    runs = {}
    for path in sorted(glob.glob(os.path.join(d, '*.json'))):
        m = re.match(r'(.+)_sp([\d.]+)_(medium|high)_(\d+)\.json$', os.path.basename(path))
        if not m:
            continue
        with open(path) as f:
            runs[m.groups()] = json.load(f)
    meshes = sorted({k[0] for k in runs}, key=lambda m: runs[(m, '0', 'medium', '1')]['scene']['triangles'])
    print('| mesh | triangles | spatial splits | vs Embree medium (rep 1; rep 2) | vs Embree high (rep 1; rep 2) |')
    print('|---|---:|---|---|---|')
    for mesh in meshes:
        for sp in ('0', '0.3'):
            cells = []
            for q in ('medium', 'high'):
                reps = []
                for rep in ('1', '2'):
                    r = runs.get((mesh, sp, q, rep))
                    if not r:
                        continue
                    sets = r['tripla'][0]['sets']
                    reps.append(' / '.join(f"{s['st_ratio_vs_embree']:.2f}" for s in sets))
                cells.append('; '.join(reps))
            tris = runs[(mesh, sp, 'medium', '1')]['scene']['triangles']
            print(f"| {mesh} | {tris:,} | {'off' if sp == '0' else 'budget ' + sp} | {cells[0]} | {cells[1]} |")
    print()
    print('| mesh | spatial splits | build, 1 thread CPU ms (median of the 4 invocations) | Embree medium / high build ms | '
          'binary SAH cost | nodes split spatially | leaf slots / triangles | bytes per triangle | visits / tris per ray (primary, diffuse, shadow) |')
    print('|---|---|---:|---|---:|---:|---:|---:|---|')
    for mesh in meshes:
        for sp in ('0', '0.3'):
            rs = [runs[k] for k in runs if k[0] == mesh and k[1] == sp]
            b = rs[0]['build']
            build_ms = statistics.median(r['build']['build_cpu_ms_1_thread'] for r in rs)
            emb = {q: statistics.median(runs[k]['embree']['build_ms'] for k in runs
                                        if k[0] == mesh and k[2] == q) for q in ('medium', 'high')}
            t = rs[0]['tripla'][0]
            counters = ', '.join(f"{s['node_visits_per_ray']:.1f} / {s['tri_tests_per_ray']:.1f}" for s in t['sets'])
            kept = b['references']
            print(f"| {mesh} | {'off' if sp == '0' else sp} | {build_ms:.0f} | {emb['medium']:.0f} / {emb['high']:.0f} | "
                  f"{b['sah_cost']:.2f} | {b.get('spatial_splits', 0)} | {b['leaf_slots'] / kept:.3f} | "
                  f"{t['bytes_per_tri']:.1f} | {counters} |")
    git = {r['machine']['git'] for r in runs.values()}
    print(f"\ntripla {', '.join(sorted(git))}; {rs[0]['machine']['cpu']}, {rs[0]['machine']['compiler']}, "
          f"{rs[0]['machine']['flags']}")


if __name__ == '__main__':
    main()
