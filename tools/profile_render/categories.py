#!/usr/bin/env python3
"""Groups `perf report --no-children --sort symbol --stdio` lines (stdin) into a render's
parts and prints each part's share of the samples, then the top symbols. The patterns are
the symbol names of core/ (a symbol that matches none lands in 'other', which is printed,
so a renamed function shows up instead of vanishing)."""
import re
import sys

CATEGORIES = [
    ('trace (BVH traversal + triangle tests)', r'trace_wide|trace<|traverse|::intersect|Accel<.*>::(closest|occluded)'),
    ('sampler (Sobol draws)', r'SobolSampler|sobol'),
    ('light sampling', r'LightSampler|DiscreteCdf'),
    ('spawn (ray origin offset)', r'offset_ray_origin|nextafter'),
    ('film', r'Film::'),
    ('shade (integrator, hit data, BSDF, camera)', r'PathIntegrator|make_surface_hit|make_shading_frame|Bsdf|bsdf|'
     r'emitted_radiance|resolve_material|sincos|Frame::|normalize|CameraRays|sample_texture|start_for<.*render_with'),
    ('BVH build', r'build_sah|Builder|bin_range|sweep|collapse_wide|open_children|summarize|PlanesCoefficients|'
     r'ProjectionCoefficients|triangle_geometry|make_leaf_records|make_wide_leaves|build_from_refs|partition'),
    ('start-up (dynamic linker)', r'_dl_|do_lookup|check_match|ld-linux|strcmp'),
]


def main():
    rows = []
    for line in sys.stdin:
        m = re.match(r'\s*([0-9.]+)%\s+\[[.k]\]\s+(.*\S)', line)
        if m:
            rows.append((float(m.group(1)), m.group(2)))
    totals = {name: 0.0 for name, _ in CATEGORIES}
    totals['other'] = 0.0
    for share, symbol in rows:
        for name, pattern in CATEGORIES:
            if re.search(pattern, symbol):
                totals[name] += share
                break
        else:
            totals['other'] += share
    for name, share in totals.items():
        print(f'{share:6.1f} %  {name}')
    print('\ntop symbols:')
    for share, symbol in rows[:15]:
        print(f'{share:6.2f} %  {symbol[:110]}')


if __name__ == '__main__':
    main()
