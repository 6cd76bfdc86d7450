#!/usr/bin/env python3
"""The release table (docs/performance.md) from run.sh's reports: per mesh, wide8 planes /
Embree on primary, diffuse and shadow rays (1 thread, median of the per-round ratios), for
Embree's default and high build quality, with the binary build rate, bytes per triangle and
the lowest agreement.
Standard library only.

Usage: table.py MESH_medium.json ...   (the MESH_high.json beside each is read too)
"""
import json
import os
import sys


def ratios(report):
    sets = report['tripla'][0]['sets']
    return ' / '.join('%.2f' % s['st_ratio_vs_embree'] for s in sets), \
        min(s['embree_agreement']['agreement'] for s in sets)


def main():
    print('| mesh | triangles | vs Embree default | vs Embree high | lowest agreement '
          '| binary build, M tri/s, 1 thread | bytes/tri (tripla / Embree default) |')
    print('|---|---:|---|---|---:|---:|---|')
    for path in sys.argv[1:]:
        medium = json.load(open(path))
        high_path = path.replace('_medium.json', '_high.json')
        high = json.load(open(high_path)) if os.path.exists(high_path) else None
        r_med, a_med = ratios(medium)
        r_high, a_high = ratios(high) if high else ('n/a', 1.0)
        n = medium['scene']['triangles']
        print('| %s | {:,} | %s | %s | %.4f %% | %.2f | %.1f / %.1f |'.format(n) % (
            os.path.basename(path).replace('_medium.json', ''), r_med, r_high,
            100 * min(a_med, a_high), medium['build']['mtris_per_cpu_s_1_thread'],
            medium['tripla'][0]['bytes_per_tri'], medium['embree']['bytes'] / n))
    m = json.load(open(sys.argv[1]))['machine']
    print()
    print('%s, %d thread; %s; %s; git %s' % (m['cpu'], m['threads'], m['compiler'], m['flags'], m['git']))


if __name__ == '__main__':
    main()
