#!/usr/bin/env python3
"""Per-sample noise of tripla (one or more variants) and of Blender's Cycles at equal spp.

    python3 tools/peer_race/cycles_noise.py --tripla build/release/app/tripla \
        --image-diff build/release/tools/image_diff/tripla_image_diff \
        --scene scenes/many-lights.gltf:320x240 --scene scenes/cornell-box.gltf:256x256 \
        --spp 16 --spp 64 --variant alias:--light-pick=alias --variant bvh:--light-pick=bvh \
        [--ref-spp 4096 --cycles-ref-spp 1024 --seeds 10,11 --threads 2 --work-dir build/cycles_noise]

Each renderer is measured against its own high-spp reference (tripla's by the first
variant, seed 1; Cycles' by tools/peer_race/cycles_render.py, seed 1): relMSE is
core/image/image_metrics' (mean of (t - r)^2 / (r^2 + 0.01), through tripla_image_diff),
averaged over the seeds, with the reference's share of the noise removed (x 1 / (1 + spp /
ref_spp): the reference has the same per-sample variance). So the numbers compare noise
per sample. The two references are checked to agree first (per-channel image means within
--mean-tolerance; a scene that does not agree is reported and its noise is still printed,
marked). Render times are printed beside them (tripla: its own render time from its --report;
Cycles: its log line "Render time (without synchronization)").
Writes a Markdown table to stdout and everything to --json.
"""
import argparse
import json
import os
import platform
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import race  # noqa: E402


def run(cmd, log=None, env=None):
    start = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    wall = time.perf_counter() - start
    if log:
        with open(log, 'w') as f:
            f.write(' '.join(cmd) + '\n' + p.stdout)
    if p.returncode != 0:
        sys.exit('failed (%d): %s\n%s' % (p.returncode, ' '.join(cmd), p.stdout[-2000:]))
    return p.stdout, wall


def diff(image_diff, test, ref):
    out, _ = run([image_diff, test, ref, '--channels', 'R,G,B'])
    rel = float(re.search(r'^rel_mse\s+(\S+)', out, re.M).group(1))
    ratios = [float(x) for x in re.findall(r'^mean_ratio \S+\s+(\S+)', out, re.M)]
    return rel, ratios


def tripla(a, scene, w, h, spp, seed, extra, out):
    return race.tripla_render(a.tripla, scene, w, h, spp, seed, a.max_bounces + 1, a.threads, out, extra)['render_s']


def cycles_render(blender, scene, w, h, spp, seed, threads, max_bounces, out):
    """One Cycles render (cycles_render.py inside Blender); its seconds: render_s, Cycles' own
    log line "Render time (without synchronization)" (printed with --debug-cycles: the path
    tracing without the scene sync, so without the import and BVH build); call_s, the render
    call (sync and BVH build included); wall_s and cpu_s, the whole Blender process's wall and
    CPU (user + system) time."""
    cmd = [blender, '-b', '--factory-startup', '--debug-cycles', '--python-exit-code', '1', '-P',
           os.path.join(HERE, 'cycles_render.py'), '--', os.path.abspath(scene), out, '--width', str(w),
           '--height', str(h), '--spp', str(spp), '--seed', str(seed), '--threads', str(threads),
           '--max-bounces', str(max_bounces)]
    # Debian's Blender embeds the system Python 3.11 but looks for its standard library
    # along PATH: a python3.11 of pyenv or a venv first on PATH hides the system numpy,
    # which Blender's glTF importer needs.
    env = dict(os.environ, PATH='/usr/bin:/bin:' + os.environ.get('PATH', ''))
    for k in ('PYTHONHOME', 'PYTHONPATH', 'VIRTUAL_ENV'):
        env.pop(k, None)
    proc, wall, cpu = race.run(cmd, env=env)
    text = proc.stdout + proc.stderr
    with open(out + '.log', 'w') as f:
        f.write(' '.join(cmd) + '\n' + text)
    call = re.search(r'cycles_render_s ([\d.]+)', text)
    own = re.search(r'Render time \(without synchronization\): ([\d.]+)', text)
    if not call or not own:
        sys.exit('%s: no render time in Blender\'s log (%s.log)' % (' '.join(cmd), out))
    return {'render_s': float(own.group(1)), 'call_s': float(call.group(1)), 'wall_s': wall, 'cpu_s': cpu,
            'command': ' '.join(cmd)}


def cycles(a, scene, w, h, spp, seed, out):
    return cycles_render(a.blender, scene, w, h, spp, seed, a.threads, a.max_bounces, out)['render_s']


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--tripla', required=True)
    ap.add_argument('--image-diff', required=True)
    ap.add_argument('--blender', default='blender')
    ap.add_argument('--scene', action='append', required=True, help='PATH:WxH')
    ap.add_argument('--spp', action='append', type=int, required=True)
    ap.add_argument('--variant', action='append', default=[], help='TAG:ARG,ARG (tripla options)')
    ap.add_argument('--ref-spp', type=int, default=4096)
    ap.add_argument('--cycles-ref-spp', type=int, default=1024)
    ap.add_argument('--seeds', default='10,11')
    ap.add_argument('--threads', type=int, default=2)
    ap.add_argument('--max-bounces', type=int, default=7, help="Cycles' max_bounces = tripla's --max-depth - 1")
    ap.add_argument('--mean-tolerance', type=float, default=0.01)
    ap.add_argument('--no-cycles', action='store_true')
    ap.add_argument('--work-dir', default='build/cycles_noise')
    ap.add_argument('--json', default=None)
    a = ap.parse_args()
    variants = [(v.split(':', 1)[0], [x for x in v.split(':', 1)[1].split(',') if x]) for v in a.variant] or [('tripla', [])]
    seeds = [int(s) for s in a.seeds.split(',')]
    os.makedirs(a.work_dir, exist_ok=True)
    git = subprocess.run(['git', '-C', HERE, 'rev-parse', '--short', 'HEAD'], stdout=subprocess.PIPE, text=True).stdout.strip()
    results = {'meta': {'command': ' '.join(sys.argv), 'git': git, 'machine': platform.processor() or platform.machine(),
                        'date': time.strftime('%Y-%m-%d %H:%M'), 'seeds': seeds}, 'scenes': []}
    print('| scene | spp | ' + ' | '.join('tripla %s relMSE (render s)' % t for t, _ in variants) +
          ('' if a.no_cycles else ' | Cycles relMSE (render s) | ' + ' | '.join('%s / Cycles' % t for t, _ in variants)) + ' |')
    print('|---|---:|' + '---:|' * (len(variants) + (0 if a.no_cycles else 1 + len(variants))))
    for spec in a.scene:
        path, size = spec.rsplit(':', 1)
        w, h = (int(x) for x in size.split('x'))
        name = os.path.splitext(os.path.basename(path))[0]
        d = os.path.join(a.work_dir, name)
        os.makedirs(d, exist_ok=True)
        ref = os.path.join(d, 'ref_tripla_%d_%dx%d.exr' % (a.ref_spp, w, h))
        if not os.path.exists(ref):
            tripla(a, path, w, h, a.ref_spp, 1, variants[0][1], ref)
        entry = {'scene': path, 'width': w, 'height': h, 'rows': []}
        cref = None
        if not a.no_cycles:
            cref = os.path.join(d, 'ref_cycles_%d_%dx%d.exr' % (a.cycles_ref_spp, w, h))
            if not os.path.exists(cref):
                cycles(a, path, w, h, a.cycles_ref_spp, 1, cref)
            _, ratios = diff(a.image_diff, cref, ref)
            entry['cycles_over_tripla_mean'] = ratios
            entry['agree'] = all(abs(r - 1.0) <= a.mean_tolerance for r in ratios)
        for spp in a.spp:
            row = {'spp': spp}
            for tag, extra in variants:
                rels, times = [], []
                for seed in seeds:
                    out = os.path.join(d, 't_%s_%d_%d.exr' % (tag, spp, seed))
                    times.append(tripla(a, path, w, h, spp, seed, extra, out))
                    rels.append(diff(a.image_diff, out, ref)[0] / (1.0 + spp / a.ref_spp))
                row[tag] = {'rel_mse': sum(rels) / len(rels), 'per_seed': rels, 'render_s': sorted(times)[len(times) // 2]}
            if cref:
                rels, times = [], []
                for seed in seeds:
                    out = os.path.join(d, 'c_%d_%d.exr' % (spp, seed))
                    times.append(cycles(a, path, w, h, spp, seed, out))
                    rels.append(diff(a.image_diff, out, cref)[0] / (1.0 + spp / a.cycles_ref_spp))
                row['cycles'] = {'rel_mse': sum(rels) / len(rels), 'per_seed': rels, 'render_s': sorted(times)[len(times) // 2]}
            entry['rows'].append(row)
            cells = ['%.4e (%.2f)' % (row[t]['rel_mse'], row[t]['render_s']) for t, _ in variants]
            if cref:
                c = row['cycles']['rel_mse']
                cells.append('%.4e (%.2f)' % (c, row['cycles']['render_s']))
                cells += ['%.3f' % (row[t]['rel_mse'] / c) for t, _ in variants]
            label = name + ('' if cref is None or entry['agree'] else ' (references disagree: %s)' %
                            ' '.join('%.4f' % r for r in entry['cycles_over_tripla_mean']))
            print('| %s %dx%d | %d | %s |' % (label, w, h, spp, ' | '.join(cells)), flush=True)
        results['scenes'].append(entry)
    if a.json:
        with open(a.json, 'w') as f:
            json.dump(results, f, indent=1)


if __name__ == '__main__':
    main()
