#!/usr/bin/env python3
"""tripla against Mitsuba 3 (scalar_rgb, path integrator, box filter) on the same scenes, in
one run: equal samples per pixel and equal error. See tools/peer_race/README.md.

For every scene:
1. converts the glTF to Mitsuba XML (gltf_to_mitsuba.py: same camera, materials, emission,
   max depth, resolution, box filter);
2. renders Mitsuba's reference at --ref-spp (seed 1) and estimates its own relMSE;
3. renders both at --spp (seed 0) and checks that the two images agree within noise: per
   channel image means within --mean-tolerance of the reference's, and tripla's 8x8-block
   relMSE against the reference at most --block-factor x Mitsuba's (both images carry
   their own noise plus the reference's). A scene that fails is reported and not timed;
4. equal spp: --runs alternating runs of each (tripla, Mitsuba, tripla, ...); medians of the
   whole-process wall time, of each renderer's own render time and of the whole process's
   CPU time (user + system: on a shared, loaded machine it depends less on the load);
5. equal error: the target is Mitsuba's relMSE at --spp; tripla renders at --spp, --spp/2,
   ... and the smallest count that is at most the target is timed (--runs, median), again
   alternating with Mitsuba at --spp.
relMSE is core/image/image_metrics' (via tripla_image_diff, epsilon 1e-2). Writes JSON and a
markdown table with the command, machine and git revision.
"""
import argparse
import json
import os
import platform
import re
import shlex
import statistics
import subprocess
import sys
import resource
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def run(cmd, **kw):
    """Runs cmd; returns the process, its wall seconds and its CPU seconds (user + system of
    the waited-for children, which on a shared machine depends less on the load than wall)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, text=True, **kw)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if p.returncode != 0:
        sys.exit(f'race: failed ({p.returncode}): {shlex.join(cmd)}\n{p.stderr}{p.stdout}')
    return p, wall, cpu


def diff(image_diff, test, ref):
    p = subprocess.run([image_diff, test, ref, '--block', '8'], stdin=subprocess.DEVNULL,
                       capture_output=True, text=True)
    out = p.stdout + p.stderr
    m = {'rel_mse': float(re.search(r'rel_mse\s+(\S+)', out).group(1)),
         'block_rel_mse': float(re.search(r'block_rel_mse\s+(\S+)', out).group(1))}
    m['mean_ratio'] = {c: float(v) for c, v in re.findall(r'mean_ratio (\S+)\s+(\S+)', out)}
    return m


def tripla_render(tripla, scene, width, height, spp, seed, max_depth, threads, out, extra=()):
    """One tripla render; its whole-process wall and CPU seconds and its own render and BVH
    build seconds (from its --report JSON, written beside the image)."""
    cmd = [tripla, scene, '--spp', str(spp), '--seed', str(seed), '--width', str(width), '--height', str(height),
           '--max-depth', str(max_depth), '--threads', str(threads), '-o', out, '--force', '--report',
           out + '.json', *extra]
    _, wall, cpu = run(cmd)
    with open(out + '.json') as f:
        report = json.load(f)
    return {'wall_s': wall, 'cpu_s': cpu, 'render_s': report['time_ms']['render'] / 1e3,
            'build_s': report['time_ms']['build'] / 1e3, 'command': shlex.join(cmd)}


def mitsuba_render(python, xml, spp, seed, threads, out, variant='scalar_rgb', env=None):
    """One Mitsuba render through mitsuba_render.py (the venv's python; env: the environment
    llvm_ad_rgb needs); whole-process wall and CPU seconds and Mitsuba's load and render seconds."""
    cmd = [python, os.path.join(HERE, 'mitsuba_render.py'), xml, out, '--spp', str(spp), '--seed', str(seed),
           '--threads', str(threads), '--variant', variant]
    p, wall, cpu = run(cmd, env=env)
    r = json.loads(p.stdout.strip().splitlines()[-1])
    return {'wall_s': wall, 'cpu_s': cpu, 'render_s': r['render_s'], 'load_s': r['load_s'], 'command': shlex.join(cmd)}


def to_mitsuba(scene, out_dir, width, height, spp, max_depth):
    """Converts the glTF to out_dir/scene.xml (gltf_to_mitsuba.py); tripla's max_depth."""
    run([sys.executable, os.path.join(HERE, 'gltf_to_mitsuba.py'), scene, out_dir, '--width', str(width),
         '--height', str(height), '--spp', str(spp), '--max-depth', str(max_depth)])
    return os.path.join(out_dir, 'scene.xml')


class Race:
    def __init__(self, a):
        self.a = a
        os.makedirs(a.work_dir, exist_ok=True)

    def tripla(self, scene, spp, seed, out):
        s = self.scene_args[scene['name']]
        return tripla_render(self.a.tripla, scene['path'], s['width'], s['height'], spp, seed, self.a.max_depth,
                             self.a.threads, out)

    def mitsuba(self, scene, spp, seed, out):
        xml = os.path.join(self.a.work_dir, scene['name'], 'scene.xml')
        return mitsuba_render(self.a.python, xml, spp, seed, self.a.threads, out)

    def race_scene(self, scene):
        a, name = self.a, scene['name']
        d = os.path.join(a.work_dir, name)
        to_mitsuba(scene['path'], d, scene['width'], scene['height'], a.spp, a.max_depth)
        ref = os.path.join(d, f'mitsuba_ref_{a.ref_spp}.exr')
        if a.reuse_reference and os.path.exists(ref) and os.path.exists(ref + '.json'):
            print(f'{name}: reusing the Mitsuba reference {ref}', flush=True)
            with open(ref + '.json') as f:
                ref_run = json.load(f)
        else:
            print(f'{name}: Mitsuba reference at {a.ref_spp} spp ...', flush=True)
            ref_run = self.mitsuba(scene, a.ref_spp, 1, ref)
            with open(ref + '.json', 'w') as f:
                json.dump(ref_run, f)
        t_img, m_img = os.path.join(d, 'tripla.exr'), os.path.join(d, 'mitsuba.exr')
        t_runs, m_runs = [], []
        print(f'{name}: equal spp ({a.spp}), {a.runs} runs each ...', flush=True)
        for _ in range(a.runs):
            t_runs.append(self.tripla(scene, a.spp, 0, t_img))
            m_runs.append(self.mitsuba(scene, a.spp, 0, m_img))
        t_err, m_err = diff(a.image_diff, t_img, ref), diff(a.image_diff, m_img, ref)
        agree = (all(abs(v - 1) <= a.mean_tolerance for v in t_err['mean_ratio'].values())
                 and t_err['block_rel_mse'] <= a.block_factor * m_err['block_rel_mse'])
        result = {'scene': name, 'path': scene['path'], 'width': scene['width'], 'height': scene['height'],
                  'spp': a.spp, 'ref_spp': a.ref_spp, 'ref_render_s': ref_run['render_s'],
                  # relMSE falls as 1/spp for Mitsuba's independent sampler, so its reference
                  # carries about this much of the relMSE measured against it.
                  'ref_rel_mse_estimate': m_err['rel_mse'] * a.spp / a.ref_spp,
                  'tripla_error': t_err, 'mitsuba_error': m_err, 'agree_within_noise': agree,
                  'tripla_command': t_runs[0]['command'], 'mitsuba_command': m_runs[0]['command']}
        if not agree:
            print(f'{name}: images do NOT agree within noise: {t_err} vs {m_err}; not timed', flush=True)
            return result
        med = lambda runs, k: statistics.median(r[k] for r in runs)
        result['equal_spp'] = {
            'tripla_wall_s': med(t_runs, 'wall_s'), 'mitsuba_wall_s': med(m_runs, 'wall_s'),
            'tripla_render_s': med(t_runs, 'render_s'), 'tripla_build_s': med(t_runs, 'build_s'),
            'mitsuba_render_s': med(m_runs, 'render_s'),
            'speedup_wall': med(m_runs, 'wall_s') / med(t_runs, 'wall_s'),
            'speedup_render': med(m_runs, 'render_s') / med(t_runs, 'render_s'),
            'tripla_cpu_s': med(t_runs, 'cpu_s'), 'mitsuba_cpu_s': med(m_runs, 'cpu_s'),
            'speedup_cpu': med(m_runs, 'cpu_s') / med(t_runs, 'cpu_s'),
            'tripla_wall_runs_s': [r['wall_s'] for r in t_runs], 'mitsuba_wall_runs_s': [r['wall_s'] for r in m_runs],
            'tripla_cpu_runs_s': [r['cpu_s'] for r in t_runs], 'mitsuba_cpu_runs_s': [r['cpu_s'] for r in m_runs]}
        target = m_err['rel_mse']

        def rel_mse_at(count):
            img = os.path.join(d, f'tripla_{count}.exr')
            self.tripla(scene, count, 0, img)
            return diff(a.image_diff, img, ref)['rel_mse']

        spp, chosen = a.spp, None
        while spp >= 1:
            e = rel_mse_at(spp)
            if e <= target:
                chosen = (spp, e)
            else:
                break
            spp //= 2
        # Between the passing power of two and the failing half, bisection on the count
        # (relMSE falls roughly as 1/spp, so 16 passing with half the target's error means
        # ~8-10 would too; the halving alone could not say so). Monotone as the halving is:
        # each count is one render with seed 0.
        if chosen:
            failing = spp if spp >= 1 else 0
            for _ in range(a.refine_steps):
                if chosen[0] - failing <= 1:
                    break
                mid = (chosen[0] + failing) // 2
                e = rel_mse_at(mid)
                if e <= target:
                    chosen = (mid, e)
                else:
                    failing = mid
        if chosen:
            # Timed again, alternating with Mitsuba at --spp, so that the ratio comes from
            # runs made under the same machine load (a shared machine drifts between phases).
            runs, m_again = [], []
            for _ in range(a.runs):
                runs.append(self.tripla(scene, chosen[0], 0, os.path.join(d, f'tripla_{chosen[0]}.exr')))
                m_again.append(self.mitsuba(scene, a.spp, 0, m_img))
            result['equal_error'] = {
                'target_rel_mse': target, 'tripla_spp': chosen[0], 'tripla_rel_mse': chosen[1],
                'tripla_wall_s': med(runs, 'wall_s'), 'tripla_render_s': med(runs, 'render_s'),
                'mitsuba_wall_s': med(m_again, 'wall_s'), 'mitsuba_render_s': med(m_again, 'render_s'),
                'speedup_wall': med(m_again, 'wall_s') / med(runs, 'wall_s'),
                'speedup_render': med(m_again, 'render_s') / med(runs, 'render_s'),
                'speedup_cpu': med(m_again, 'cpu_s') / med(runs, 'cpu_s')}
        else:
            result['equal_error'] = {'target_rel_mse': target, 'tripla_spp': None,
                                     'note': f'tripla at {a.spp} spp does not reach the target'}
        return result


def git_revision():
    try:
        rev = subprocess.run(['git', '-C', HERE, 'rev-parse', '--short', 'HEAD'], capture_output=True,
                             text=True).stdout.strip()
        dirty = subprocess.run(['git', '-C', HERE, 'status', '--porcelain', '--untracked-files=no'],
                               capture_output=True, text=True).stdout.strip()
        return rev + ('-dirty' if dirty else '')
    except OSError:
        return 'unknown'


def cpu_name():
    try:
        with open('/proc/cpuinfo') as f:
            for line in f:
                if line.startswith('model name'):
                    return line.split(':', 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def markdown(results, meta):
    rows = ['| scene | px | spp | tripla s | Mitsuba s | speed-up (wall / render / cpu) | equal error: tripla spp, s | speed-up (wall / render / cpu) | agree |',
            '|---|---|---|---|---|---|---|---|---|']
    for r in results:
        if 'equal_spp' not in r:
            rows.append(f'| {r["scene"]} | {r["width"]}x{r["height"]} | {r["spp"]} | - | - | - | - | - | **no** |')
            continue
        e, q = r['equal_spp'], r['equal_error']
        eq = (f'{q["tripla_spp"]}, {q["tripla_wall_s"]:.2f}' if q.get('tripla_spp') else 'not reached')
        eqs = (f'{q["speedup_wall"]:.2f}x / {q["speedup_render"]:.2f}x / {q["speedup_cpu"]:.2f}x'
               if q.get('tripla_spp') else '-')
        rows.append(f'| {r["scene"]} | {r["width"]}x{r["height"]} | {r["spp"]} | {e["tripla_wall_s"]:.2f} | '
                    f'{e["mitsuba_wall_s"]:.2f} | {e["speedup_wall"]:.2f}x / {e["speedup_render"]:.2f}x / {e["speedup_cpu"]:.2f}x | {eq} | {eqs} | yes |')
    return '\n'.join(rows) + f'\n\n{meta["machine"]}, {meta["threads"]} threads, tripla {meta["git"]}, ' \
        f'Mitsuba {meta["mitsuba"]}; `{meta["command"]}`\n'


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--tripla', required=True)
    p.add_argument('--image-diff', required=True)
    p.add_argument('--python', required=True, help="the venv's python with mitsuba (tools/peer_race/setup_venv.sh)")
    p.add_argument('--scene', action='append', required=True, help='PATH:WIDTHxHEIGHT')
    p.add_argument('--spp', type=int, default=64)
    p.add_argument('--ref-spp', type=int, default=1024)
    p.add_argument('--max-depth', type=int, default=8)
    p.add_argument('--threads', type=int, default=2)
    p.add_argument('--runs', type=int, default=3)
    p.add_argument('--refine-steps', type=int, default=4,
                   help='equal error: bisection steps on the spp between the passing power of two and the failing half')
    p.add_argument('--mean-tolerance', type=float, default=0.01)
    p.add_argument('--block-factor', type=float, default=2.0)
    p.add_argument('--work-dir', default='build/peer_race')
    p.add_argument('--reuse-reference', action='store_true',
                   help='keep a reference an earlier race left in --work-dir (same scene, size, --ref-spp)')
    p.add_argument('--json', default='build/peer_race/race.json')
    p.add_argument('--markdown', default='build/peer_race/race.md')
    a = p.parse_args()
    scenes = []
    for s in a.scene:
        path, size = s.rsplit(':', 1)
        w, h = (int(v) for v in size.split('x'))
        scenes.append({'name': os.path.splitext(os.path.basename(path))[0], 'path': path, 'width': w, 'height': h})
    race = Race(a)
    race.scene_args = {s['name']: s for s in scenes}
    mitsuba_version = subprocess.run([a.python, '-c', 'import mitsuba; print(mitsuba.__version__)'],
                                     capture_output=True, text=True).stdout.strip()
    meta = {'command': shlex.join([os.path.relpath(sys.argv[0])] + sys.argv[1:]), 'git': git_revision(),
            'machine': f'{cpu_name()}, {os.cpu_count()} hardware threads', 'threads': a.threads,
            'mitsuba': mitsuba_version, 'date_utc': time.strftime('%Y-%m-%d %H:%M', time.gmtime()),
            'load_average_at_start': os.getloadavg()}
    results = [race.race_scene(s) for s in scenes]
    meta['load_average_at_end'] = os.getloadavg()
    with open(a.json, 'w') as f:
        json.dump({'meta': meta, 'results': results}, f, indent=2)
    md = markdown(results, meta)
    with open(a.markdown, 'w') as f:
        f.write(md)
    print(md)


if __name__ == '__main__':
    main()
