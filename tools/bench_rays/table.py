#!/usr/bin/env python3
"""Merges tripla_bench_rays --json reports of repeated runs on one scene into the markdown
tables of docs/performance.md: each number is the median over the runs (each run's
number already being the median of its --runs interleaved rounds); agreement is the lowest
over the runs. Standard library only.

Usage: table.py run1.json run2.json ...
"""
import json
import statistics
import sys


def med(values):
    return statistics.median(values)


def main():
    runs = [json.load(open(p)) for p in sys.argv[1:]]
    if not runs:
        sys.exit('usage: table.py run.json...')
    first = runs[0]
    m = first['machine']
    b = [r['build'] for r in runs]
    print('%s, %d triangles; %s, %d threads; %s; %s; git %s; %d runs' % (
        first['scene']['file'], first['scene']['triangles'], m['cpu'], m['threads'],
        m['compiler'], m['flags'], m['git'], len(runs)))
    print()
    print('binary build: %.1f ms CPU on 1 thread = %.2f M triangles/s per core '
          '(%d degenerate left out), SAH cost %.2f, depth %d, %.2f tris/leaf, '
          'identical for 1 and %d threads: %s' % (
              med([x['build_cpu_ms_1_thread'] for x in b]),
              med([x['mtris_per_cpu_s_1_thread'] for x in b]), b[0]['degenerate'],
              b[0]['sah_cost'], b[0]['depth'], b[0]['mean_leaf_size'], m['threads'],
              all(x['identical_for_1_and_n_threads'] for x in b)))
    if 'collapse' in first:
        for w in ('wide4', 'wide8'):
            c = [r['collapse'][w] for r in runs]
            print('%s collapse: %.1f ms CPU, SAH cost %.2f, %.2f children/node, %.2f tris/pack' % (
                w, med([x['collapse_ms'] for x in c]), c[0]['sah_cost'], c[0]['mean_children'],
                c[0]['mean_lanes_filled']))
    if 'embree' in first:
        print('Embree %s build (quality %s): %.1f ms on %d threads' % (
            first['embree']['version'], first['embree'].get('build_quality', 'medium'),
            med([r['embree']['build_ms'] for r in runs]), m['threads']))
    print()
    bpt = {}
    for e in first['tripla']:
        bpt[(e['bvh'], e['isect'])] = e['bytes_per_tri']
    print('bytes per triangle (nodes + records/packs + ids): ' + ', '.join(
        '%s %s %.1f' % (k[0], k[1], v) for k, v in bpt.items()))
    print()
    t = m['threads']
    print('| set | rays | bvh | isect | 1-thread Mrays/s | %d-thread Mrays/s | 1t / Embree | '
          '%dt / Embree | visits/ray | tris/ray | agree with Embree | same prim |' % (t, t))
    print('|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|')
    sets = [s['set'] for s in first['tripla'][0]['sets']]
    for si, name in enumerate(sets):
        if 'embree' in first:
            e = [r['embree']['sets'][si] for r in runs]
            print('| %s | %d | embree | | %.2f | %.2f | 1.00 | 1.00 | | | | |' % (
                name, first['tripla'][0]['sets'][si]['rays'],
                med([x['st_mrays_per_s'] for x in e]), med([x['mt_mrays_per_s'] for x in e])))
        for ei, entry in enumerate(first['tripla']):
            xs = [r['tripla'][ei]['sets'][si] for r in runs]
            x0 = xs[0]
            ratio = ''
            if 'st_ratio_vs_embree' in x0:
                ratio = '%.2f | %.2f' % (med([x['st_ratio_vs_embree'] for x in xs]),
                                         med([x['mt_ratio_vs_embree'] for x in xs]))
            else:
                ratio = ' | '
            agree = same = ''
            if 'embree_agreement' in x0:
                agree = '%.4f %%' % (100 * min(x['embree_agreement']['agreement'] for x in xs))
                a = x0['embree_agreement']
                if a['both_hit']:
                    same = '%.4f %%' % (100.0 * a['same_prim'] / a['both_hit'])
            print('| %s | %d | %s | %s | %.2f | %.2f | %s | %.1f | %.1f | %s | %s |' % (
                name, x0['rays'], entry['bvh'], entry['isect'],
                med([x['st_mrays_per_s'] for x in xs]), med([x['mt_mrays_per_s'] for x in xs]),
                ratio, x0['node_visits_per_ray'], x0['tri_tests_per_ray'], agree, same))
    relative_to_planes(runs, sets)


def relative_to_planes(runs, sets):
    """Cost of each record against `planes` on the same layout: per run, the ratio of the
    two records' ratios to Embree (each a median of same-round ratios), then the median over
    runs; printed only when a layout has `planes` and another record."""
    entries = runs[0]['tripla']
    rows = []
    for ei, e in enumerate(entries):
        base = [j for j, b in enumerate(entries) if b['bvh'] == e['bvh'] and b['isect'] == 'planes']
        if not base or e['isect'] == 'planes' or 'st_ratio_vs_embree' not in e['sets'][0]:
            continue
        bi = base[0]
        for si, name in enumerate(sets):
            st = [r['tripla'][ei]['sets'][si]['st_ratio_vs_embree'] /
                  r['tripla'][bi]['sets'][si]['st_ratio_vs_embree'] for r in runs]
            mt = [r['tripla'][ei]['sets'][si]['mt_ratio_vs_embree'] /
                  r['tripla'][bi]['sets'][si]['mt_ratio_vs_embree'] for r in runs]
            rows.append((e['bvh'], e['isect'], name, med(st), min(st), max(st), med(mt)))
    if not rows:
        return
    print()
    print('| bvh | isect | set | 1 thread / planes (median, min-max over runs) | %d threads / planes |'
          % runs[0]['machine']['threads'])
    print('|---|---|---|---:|---:|')
    for bvh, isect, name, st, lo, hi, mt in rows:
        print('| %s | %s | %s | %.3f (%.3f-%.3f) | %.3f |' % (bvh, isect, name, st, lo, hi, mt))


if __name__ == '__main__':
    main()
