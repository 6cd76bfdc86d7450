#!/usr/bin/env python3
"""The noise-and-efficiency table: tripla against Blender's Cycles (CPU), Mitsuba 3 llvm_ad_rgb
and Mitsuba 3 scalar_rgb on the race scenes, at several spp, in one scripted run.

    python3 tools/peer_race/race_table.py --tripla build/bench/app/tripla \\
        --image-diff build/bench/tools/image_diff/tripla_image_diff \\
        --python build/peer_race/venv/bin/python \\
        --scene scenes/cornell-box.gltf:256x256 --scene scenes/furnace.gltf:128x128 \\
        [--spp 16,64,256 --seeds 10,11 --runs 3 --ref-spp 4096 --peer-ref-spp 1024 \\
         --max-depth 8 --threads 2 --work-dir build/race_table --json OUT.json --markdown OUT.md]

Per scene (tools/peer_race/README.md, "The noise-and-efficiency table"):
1. References: every renderer renders its own at a high spp with seed 1 (tripla --ref-spp,
   the peers --peer-ref-spp), cached in --work-dir (tripla's under its binary's hash, so a
   changed tripla renders a new one; the peers' are kept). Each peer's reference must agree
   with tripla's: every channel's image mean within --mean-tolerance. A peer that does not is
   reported as disagreeing and gets no ratios.
2. Test renders at every --spp, --runs alternating runs (run i: every spp, and at each spp
   tripla, Cycles, llvm_ad_rgb, scalar_rgb in turn), run i with seed --seeds[i mod n];
   llvm_ad_rgb gets one untimed warm-up render at each spp first (its kernels are compiled
   and cached per spp). Each render's own render time (tripla: --report's render; Cycles: its
   log line "Render time (without synchronization)"; Mitsuba: the mi.render call, synced) and
   the whole process's wall time; medians over the runs. The test renders are cached too, in
   a folder named after tripla's binary hash, so an interrupted run resumes (--fresh: not).
3. relMSE (core/image/image_metrics' mean of (t - r)^2 / (r^2 + 0.01) through
   tripla_image_diff, RGB) of each seed's image against the renderer's own reference, averaged
   over the seeds, with the reference's share removed: measured(s) = c s^-k (1 + (s / R)^k)
   for a reference of R spp with the same per-sample noise, k fitted with the slope
   (remove_reference_share). The slope is the least-squares fit of log relMSE on log spp.
4. tripla / peer relMSE at each spp, and the equal-error efficiency ratio
   (peer relMSE x peer time) / (tripla relMSE x tripla time), with render times and with wall
   times: relMSE x time does not depend on spp for a 1/spp estimator, so it says how much
   longer the peer needs for tripla's error. The targets (relMSE at most Cycles', efficiency
   at least 2x Cycles' and 3x each Mitsuba's) are marked met or not, on render times.
Writes --json (every run's numbers, commands and the machine) and --markdown (the tables).
"""
import argparse
import glob
import hashlib
import json
import math
import os
import platform
import shlex
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import cycles_noise  # noqa: E402
import race  # noqa: E402

PEERS = ('cycles', 'mitsuba-llvm', 'mitsuba-scalar')
LABEL = {'tripla': 'tripla', 'cycles': 'Cycles 3.4 CPU', 'mitsuba-llvm': 'Mitsuba 3 llvm_ad_rgb',
         'mitsuba-scalar': 'Mitsuba 3 scalar_rgb'}
VARIANT = {'mitsuba-llvm': 'llvm_ad_rgb', 'mitsuba-scalar': 'scalar_rgb'}
TARGET = {'cycles': 2.0, 'mitsuba-llvm': 3.0, 'mitsuba-scalar': 3.0}


# --- arithmetic (race_table_test.py) ---------------------------------------------------------

def slope(spps, values):
    """Least-squares slope of log(value) on log(spp): -1 for an estimator whose variance falls
    as 1/spp."""
    xs = [math.log(s) for s in spps]
    ys = [math.log(v) for v in values]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def remove_reference_share(spps, measured, ref_spp, iterations=50):
    """The relMSE of renders at spps against a reference of ref_spp samples by the same
    renderer, other seed, without the reference's own noise. With relMSE(n) = c n^-k the
    measured value is c s^-k + c R^-k = c s^-k (1 + (s / R)^k): divided by that factor, with k
    fitted to the corrected values themselves (a fixed point, k = 1 to start: cycles_noise.py's
    x 1 / (1 + s / R)). k is kept in [0.25, 3] so that a noisy fit cannot blow the factor up.
    Returns (corrected values, fitted slope of the corrected values)."""
    k = 1.0
    corrected = [m / (1.0 + s / ref_spp) for s, m in zip(spps, measured)]
    if len(spps) < 2:
        return corrected, None
    for _ in range(iterations):
        corrected = [m / (1.0 + (s / ref_spp) ** k) for s, m in zip(spps, measured)]
        k_new = min(3.0, max(0.25, -slope(spps, corrected)))
        if abs(k_new - k) < 1e-12:
            break
        k = k_new
    return corrected, slope(spps, corrected)


def efficiency(peer_rel, peer_time, tripla_rel, tripla_time):
    """(peer relMSE x peer time) / (tripla relMSE x tripla time): > 1 means tripla reaches an
    error sooner."""
    return (peer_rel * peer_time) / (tripla_rel * tripla_time)


def means_agree(ratios, tolerance):
    return bool(ratios) and all(abs(r - 1.0) <= tolerance for r in ratios)


# --- rendering --------------------------------------------------------------------------------

def file_hash(path, n=10):
    h = hashlib.sha1()
    with open(path, 'rb') as f:
        for block in iter(lambda: f.read(1 << 20), b''):
            h.update(block)
    return h.hexdigest()[:n]


def llvm_environment(a):
    """DRJIT_LIBLLVM_PATH and LD_LIBRARY_PATH for llvm_ad_rgb: the libLLVM and libc++ of PyPI's
    karellen-llvm-core in the venv of --python (setup_venv.sh), unless --libllvm names one."""
    venv = os.path.dirname(os.path.dirname(os.path.abspath(a.python)))
    lib = a.libllvm or next(iter(sorted(glob.glob(os.path.join(venv, 'lib', 'libLLVM.so.*')))), None)
    cxx = sorted(glob.glob(os.path.join(venv, 'lib', '*', 'libc++.so.1')))
    if not lib or not os.path.exists(lib):
        sys.exit('race_table: --python %s: no libLLVM.so.* in its venv for llvm_ad_rgb (run '
                 'tools/peer_race/setup_venv.sh, or give --libllvm, or leave mitsuba-llvm out of --renderers)' % a.python)
    env = dict(os.environ, DRJIT_LIBLLVM_PATH=lib)
    if cxx:
        env['LD_LIBRARY_PATH'] = ':'.join([os.path.dirname(cxx[0])] + [p for p in [os.environ.get('LD_LIBRARY_PATH')] if p])
    return env


class Renderers:
    def __init__(self, a):
        self.a = a
        self.llvm_env = llvm_environment(a) if 'mitsuba-llvm' in a.renderers else None

    def render(self, name, scene, spp, seed, out):
        a = self.a
        if name == 'tripla':
            return race.tripla_render(a.tripla, scene['path'], scene['width'], scene['height'], spp, seed,
                                      a.max_depth, a.threads, out)
        if name == 'cycles':
            return cycles_noise.cycles_render(a.blender, scene['path'], scene['width'], scene['height'], spp, seed,
                                              a.threads, a.max_depth - 1, out)
        return race.mitsuba_render(a.python, scene['xml'], spp, seed, a.threads, out, VARIANT[name],
                                   self.llvm_env if name == 'mitsuba-llvm' else None)

    def cached(self, name, scene, spp, seed, out, fresh=False):
        """A render whose timing JSON (written after the image) is kept; rendered if absent."""
        if not fresh and os.path.exists(out + '.times.json') and os.path.exists(out):
            with open(out + '.times.json') as f:
                return json.load(f), True
        t = self.render(name, scene, spp, seed, out)
        with open(out + '.times.json', 'w') as f:
            json.dump(t, f)
        return t, False


def log(msg):
    print(time.strftime('%H:%M:%S ') + msg, flush=True)


def race_scene(a, rs, scene, tripla_hash):
    d = scene['dir']
    names = [r for r in ['tripla'] + list(PEERS) if r in a.renderers]
    entry = {'scene': scene['path'], 'width': scene['width'], 'height': scene['height'], 'references': {},
             'renderers': {}, 'compare': {}}
    if any(r in VARIANT for r in names):
        try:
            scene['xml'] = race.to_mitsuba(scene['path'], os.path.join(d, 'mitsuba'), scene['width'],
                                           scene['height'], a.spp[0], a.max_depth)
        except SystemExit as e:  # gltf_to_mitsuba refuses what it cannot convert, naming it
            entry['mitsuba_unsupported'] = str(e).strip().splitlines()[-1]
            names = [r for r in names if r not in VARIANT]
            log('%s: Mitsuba cannot render it: %s' % (scene['name'], entry['mitsuba_unsupported']))
    # 1. references, cached
    refs = {}
    for r in names:
        ref_spp = a.ref_spp if r == 'tripla' else a.peer_ref_spp
        tag = r + ('-' + tripla_hash if r == 'tripla' else '')
        refs[r] = os.path.join(d, 'ref', '%s_%dspp_depth%d.exr' % (tag, ref_spp, a.max_depth))
        os.makedirs(os.path.dirname(refs[r]), exist_ok=True)
        if not os.path.exists(refs[r] + '.times.json'):
            log('%s: %s reference at %d spp ...' % (scene['name'], r, ref_spp))
        t, _ = rs.cached(r, scene, ref_spp, 1, refs[r])
        entry['references'][r] = {'file': refs[r], 'spp': ref_spp, 'times': t}
    for r in names[1:]:
        _, ratios = cycles_noise.diff(a.image_diff, refs[r], refs['tripla'])
        e = entry['references'][r]
        e['mean_ratio_to_tripla'] = ratios
        e['agree'] = means_agree(ratios, a.mean_tolerance)
        if not e['agree']:
            log('%s: %s reference means differ from tripla\'s: %s' % (scene['name'], r, ratios))
    # 2. test renders, alternating
    sitting = os.path.join(d, 'runs-' + tripla_hash)
    os.makedirs(sitting, exist_ok=True)
    runs = {r: {s: [] for s in a.spp} for r in names}
    for i in range(a.runs):
        seed = a.seeds[i % len(a.seeds)]
        for spp in a.spp:
            for r in names:
                out = os.path.join(sitting, '%s_%dspp_run%d_seed%d.exr' % (r, spp, i, seed))
                if r == 'mitsuba-llvm' and i == 0 and (a.fresh or not os.path.exists(out + '.times.json')):
                    rs.render(r, scene, spp, 0, os.path.join(sitting, 'warmup_%d.exr' % spp))  # untimed
                t, reused = rs.cached(r, scene, spp, seed, out, a.fresh)
                t.update(image=out, seed=seed, run=i, reused=reused)
                runs[r][spp].append(t)
        log('%s: run %d of %d done' % (scene['name'], i + 1, a.runs))
    # 3. relMSE per renderer
    for r in names:
        ref_spp = entry['references'][r]['spp']
        raw, per_seed = [], {}
        for spp in a.spp:
            seen = {}
            for t in runs[r][spp]:
                if t['seed'] not in seen:
                    seen[t['seed']] = cycles_noise.diff(a.image_diff, t['image'], refs[r])
            per_seed[spp] = {str(s): v[0] for s, v in seen.items()}
            raw.append(statistics.fmean(v[0] for v in seen.values()))
            # the largest spp's images must have the reference's means (a render gone wrong)
            if spp == a.spp[-1]:
                entry.setdefault('test_mean_ratio', {})[r] = [v[1] for v in seen.values()]
        corrected, fitted = remove_reference_share(a.spp, raw, ref_spp)
        med = lambda spp, k: statistics.median(t[k] for t in runs[r][spp])  # noqa: E731
        entry['renderers'][r] = {
            'slope': fitted, 'rel_mse_measured': dict(zip(map(str, a.spp), raw)),
            'rel_mse': dict(zip(map(str, a.spp), corrected)), 'rel_mse_per_seed': {str(s): v for s, v in per_seed.items()},
            'render_s': {str(s): med(s, 'render_s') for s in a.spp}, 'wall_s': {str(s): med(s, 'wall_s') for s in a.spp},
            'test_means_agree': all(means_agree(x, a.mean_tolerance) for x in entry['test_mean_ratio'][r]),
            'runs': {str(s): runs[r][s] for s in a.spp}}
    # 4. tripla against each peer
    t = entry['renderers']['tripla']
    for r in names[1:]:
        p = entry['renderers'][r]
        ok = entry['references'][r]['agree'] and p['test_means_agree'] and t['test_means_agree']
        c = {'agree': ok}
        if ok:
            c['rel_mse_ratio'] = {s: t['rel_mse'][s] / p['rel_mse'][s] for s in p['rel_mse']}
            c['efficiency_render'] = {s: efficiency(p['rel_mse'][s], p['render_s'][s], t['rel_mse'][s], t['render_s'][s])
                                      for s in p['rel_mse']}
            c['efficiency_wall'] = {s: efficiency(p['rel_mse'][s], p['wall_s'][s], t['rel_mse'][s], t['wall_s'][s])
                                    for s in p['rel_mse']}
            c['target_efficiency'] = TARGET[r]
            c['efficiency_met'] = all(v >= TARGET[r] for v in c['efficiency_render'].values())
            if r == 'cycles':
                c['rel_mse_met'] = all(v <= 1.0 for v in c['rel_mse_ratio'].values())
        entry['compare'][r] = c
    return entry


# --- output -----------------------------------------------------------------------------------

def markdown(results, meta, spps, failed=()):
    cols = ' / '.join(map(str, spps))
    out = ['relMSE against the renderer\'s own reference (reference share removed), mean of seeds %s; slope of '
           'log relMSE on log spp; medians of %d alternating runs of the render time and of the whole process\'s '
           'wall time (s).' % (','.join(map(str, meta['seeds'])), meta['runs']), '',
           '| scene | renderer | ' + ' | '.join('relMSE %d' % s for s in spps) + ' | slope | render s (%s) | wall s (%s) |'
           % (cols, cols), '|---|---|' + '---:|' * (len(spps) + 3)]
    for e in results:
        name = '%s %dx%d' % (os.path.splitext(os.path.basename(e['scene']))[0], e['width'], e['height'])
        for r, v in e['renderers'].items():
            flag = '' if r == 'tripla' or e['references'][r]['agree'] else ' (means disagree)'
            out.append('| %s | %s%s | %s | %.3f | %s | %s |' % (
                name, LABEL[r], flag, ' | '.join('%.3e' % v['rel_mse'][str(s)] for s in spps), v['slope'],
                ' / '.join('%.2f' % v['render_s'][str(s)] for s in spps),
                ' / '.join('%.2f' % v['wall_s'][str(s)] for s in spps)))
    out += ['', 'tripla against each peer: relMSE ratio tripla / peer at equal spp, and the efficiency ratio '
            '(peer relMSE x peer time) / (tripla relMSE x tripla time); target: relMSE ratio <= 1 against Cycles, '
            'efficiency >= 2x Cycles, >= 3x each Mitsuba (render times, at every spp).', '',
            '| scene | peer | relMSE ratio (%s) | efficiency, render time (%s) | efficiency, wall time (%s) | target met |'
            % (cols, cols, cols), '|---|---|---:|---:|---:|---|']
    for e in results:
        name = '%s %dx%d' % (os.path.splitext(os.path.basename(e['scene']))[0], e['width'], e['height'])
        for r, c in e['compare'].items():
            if not c['agree']:
                tests = ' / '.join(' '.join('%.4f' % x for x in seed) for seed in e['test_mean_ratio'][r])
                out.append('| %s | %s | means disagree: reference / tripla\'s %s; %d-spp renders / own reference %s '
                           '| - | - | - |' % (name, LABEL[r], ' '.join('%.4f' % x for x in e['references'][r]
                                                                      ['mean_ratio_to_tripla']), spps[-1], tests))
                continue
            met = ['efficiency %s (>= %gx)' % ('yes' if c['efficiency_met'] else 'no', c['target_efficiency'])]
            if 'rel_mse_met' in c:
                met.insert(0, 'relMSE %s' % ('yes' if c['rel_mse_met'] else 'no'))
            out.append('| %s | %s | %s | %s | %s | %s |' % (
                name, LABEL[r], ' / '.join('%.3f' % c['rel_mse_ratio'][str(s)] for s in spps),
                ' / '.join('%.2f' % c['efficiency_render'][str(s)] for s in spps),
                ' / '.join('%.2f' % c['efficiency_wall'][str(s)] for s in spps), ', '.join(met)))
        if 'mitsuba_unsupported' in e:
            out.append('| %s | Mitsuba 3 | not convertible: %s | - | - | - |' % (name, e['mitsuba_unsupported']))
    out += ['| %s | - | failed: %s | - | - | - |' % (f['scene'], f['error'].strip().splitlines()[0]) for f in failed]
    out += ['', '%s; %d threads; tripla %s (binary %s); %s; Mitsuba %s; %s UTC; load average %s at the start, %s at the '
            'end; %.0f s.' % (meta['machine'], meta['threads'], meta['tripla_revision'], meta['tripla_hash'],
                              meta['blender'], meta['mitsuba'], meta['date_utc'], meta['load_average_at_start'],
                              meta.get('load_average_at_end'), meta.get('elapsed_s', 0)),
            '', '`%s`' % meta['command'], '']
    return '\n'.join(out)


def parse_scene(spec, work_dir, parser):
    path, sep, size = spec.rpartition(':')
    try:
        w, h = (int(v) for v in size.split('x'))
        if not sep or w <= 0 or h <= 0:
            raise ValueError
    except ValueError:
        parser.error('--scene %s: expected PATH:WIDTHxHEIGHT' % spec)
    if not os.path.isfile(path):
        parser.error('--scene %s: no such file' % path)
    name = os.path.splitext(os.path.basename(path))[0]
    return {'name': name, 'path': path, 'width': w, 'height': h,
            'dir': os.path.join(work_dir, '%s_%dx%d_%s' % (name, w, h, file_hash(path, 8)))}


def int_list(text):
    try:
        values = [int(v) for v in text.split(',') if v]
    except ValueError:
        values = []
    if not values or min(values) <= 0:
        raise argparse.ArgumentTypeError('expected positive integers separated by commas: %r' % text)
    return values


def versions(a):
    v = {}
    try:
        v['blender'] = subprocess.run([a.blender, '--version'], capture_output=True, text=True).stdout.splitlines()[0]
    except (OSError, IndexError):
        v['blender'] = 'Blender (none)'
    v['mitsuba'] = subprocess.run([a.python, '-c', 'import mitsuba; print(mitsuba.__version__)'],
                                  capture_output=True, text=True).stdout.strip() or 'none'
    return v


def tripla_revision(report):
    """The git revision tripla's --report says it was built from."""
    try:
        with open(report) as f:
            return json.load(f)['machine']['git']
    except (OSError, KeyError, ValueError):
        return 'unknown'


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--tripla', required=True, help='the tripla binary (a bench or release build)')
    p.add_argument('--image-diff', required=True, help='tripla_image_diff')
    p.add_argument('--python', required=True, help="the venv's python with mitsuba (tools/peer_race/setup_venv.sh)")
    p.add_argument('--blender', default='blender')
    p.add_argument('--libllvm', default=None, help="libLLVM for llvm_ad_rgb (default: the venv's karellen-llvm-core)")
    p.add_argument('--scene', action='append', required=True, help='PATH:WIDTHxHEIGHT (repeatable)')
    p.add_argument('--spp', type=int_list, default=[16, 64, 256], help='the spp counts, ascending (16,64,256)')
    p.add_argument('--seeds', type=int_list, default=[10, 11], help='seeds of the test renders (10,11)')
    p.add_argument('--runs', type=int, default=3, help='alternating runs per renderer and spp; run i takes seed i mod n (3)')
    p.add_argument('--ref-spp', type=int, default=4096, help="tripla's reference spp (4096)")
    p.add_argument('--peer-ref-spp', type=int, default=1024, help="the peers' reference spp (1024)")
    p.add_argument('--max-depth', type=int, default=8,
                   help="tripla's --max-depth; Cycles gets max_bounces = this - 1, Mitsuba max_depth = this + 1 (8)")
    p.add_argument('--threads', type=int, default=2)
    p.add_argument('--renderers', type=lambda s: s.split(','), default=['tripla'] + list(PEERS),
                   help='a subset of tripla,%s (all)' % ','.join(PEERS))
    p.add_argument('--mean-tolerance', type=float, default=0.01, help='per-channel image mean ratio allowed (0.01)')
    p.add_argument('--work-dir', default='build/race_table', help='references and renders, kept for the next run')
    p.add_argument('--fresh', action='store_true', help="render the test images again even if this tripla's are kept")
    p.add_argument('--json', default=None, help='default: tools/peer_race/results/race_table_GIT_YYYYMMDD.json')
    p.add_argument('--markdown', default=None, help='default: WORK_DIR/race_table.md')
    a = p.parse_args()
    a.spp = sorted(set(a.spp))
    bad = [r for r in a.renderers if r not in ('tripla',) + PEERS]
    if bad or 'tripla' not in a.renderers:
        p.error('--renderers: %s' % ('unknown: ' + ','.join(bad) if bad else 'tripla must be one of them'))
    if a.runs < len(a.seeds):
        p.error('--runs %d: at least one run per seed (%d seeds)' % (a.runs, len(a.seeds)))
    for opt in ('tripla', 'image_diff', 'python'):
        if not os.path.isfile(getattr(a, opt)):
            p.error('--%s %s: no such file' % (opt.replace('_', '-'), getattr(a, opt)))
    scenes = [parse_scene(s, a.work_dir, p) for s in a.scene]
    os.makedirs(a.work_dir, exist_ok=True)
    a.json = a.json or os.path.join(HERE, 'results', 'race_table_%s_%s.json' % (
        race.git_revision(), time.strftime('%Y%m%d', time.gmtime())))
    a.markdown = a.markdown or os.path.join(a.work_dir, 'race_table.md')
    rs = Renderers(a)
    tripla_hash = file_hash(a.tripla)
    meta = dict(versions(a), command=shlex.join([os.path.relpath(sys.argv[0])] + sys.argv[1:]),
                git=race.git_revision(), tripla_hash=tripla_hash,
                machine='%s, %d hardware threads' % (race.cpu_name(), os.cpu_count()), threads=a.threads,
                seeds=a.seeds, runs=a.runs, spp=a.spp, ref_spp=a.ref_spp, peer_ref_spp=a.peer_ref_spp,
                max_depth=a.max_depth, date_utc=time.strftime('%Y-%m-%d %H:%M', time.gmtime()),
                load_average_at_start=[round(x, 2) for x in os.getloadavg()], platform=platform.platform())
    results, failed, started = [], [], time.perf_counter()
    meta['tripla_revision'] = 'unknown'
    for s in scenes:
        try:
            results.append(race_scene(a, rs, s, tripla_hash))
        except SystemExit as e:  # a render that failed: the other scenes still run
            log('%s: failed: %s' % (s['name'], e))
            failed.append({'scene': s['path'], 'error': str(e)})
        if results:
            meta['tripla_revision'] = tripla_revision(results[0]['references']['tripla']['file'] + '.json')
        # written after every scene, so that a long run shows its finished scenes
        meta['load_average_at_end'] = [round(x, 2) for x in os.getloadavg()]
        meta['elapsed_s'] = round(time.perf_counter() - started, 1)
        with open(a.json, 'w') as f:
            json.dump({'meta': meta, 'scenes': results, 'failed': failed}, f, indent=1)
        with open(a.markdown, 'w') as f:
            f.write(markdown(results, meta, a.spp, failed))
    print(markdown(results, meta, a.spp, failed))
    for f in failed:
        print('race_table: %s failed: %s' % (f['scene'], f['error'].splitlines()[0]), file=sys.stderr)
    sys.exit(1 if failed else 0)


if __name__ == '__main__':
    main()
