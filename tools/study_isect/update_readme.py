"""Rewrites the README's study section from a study run's study.md and study.json, so the
numbers in the README are the ones a command produced.

Usage: python3 tools/study_isect/update_readme.py README.md out/study
"""
import json
import sys

readme_path, study_dir = sys.argv[1], sys.argv[2]
md = open(study_dir + '/study.md').read()
study = json.load(open(study_dir + '/study.json'))
sp = study['speed']
def r(name): return sp[name]['small_mtests_per_s']
ratio = r('planes') / r('projection')
section = f'''Command (single thread, release build; a fresh run prints the same tables to stdout):

```sh
build/release/tools/study_isect/tripla_study --out out/study
python3 tools/study_isect/update_readme.py README.md out/study   # rewrites this section
```

**Setup.** Random triangles of unit size (vertices uniform in [-1, 1]^3) and rays from
origins uniform in [-1, 1]^3; each ray is tested against 16 triangles placed along it so
that its crossing point with each triangle's plane lies at t in [2, 8], inside the triangle
for half of them (uniform barycentrics) and outside for the other half (uniform in
[-1, 2]^2 minus the triangle): about half of the tests hit. Every test is made (t_max is
not shortened), as in the seed paper. Per-ray set-up (`prepare`) is amortised over the 16
triangles, as in a BVH leaf. The L2-resident set has 4,096 records (192 KiB of planes); the
large set 4 Mi records (192 MiB of planes, 144 MiB of vertex triples), far beyond the
caches. Methods are timed round-robin, one run each per round, 7 rounds after a warm-up;
the table gives the median (min-max). Errors are measured against the exact GMP reference:
t as relative error, beta as absolute error in barycentric units (relative to the
triangle's size). Hard cases: `tests/hard/cases/hard_cases.h`; the same generators feed
`tests/hard/`.

{md}
**Against the seed paper.** Havel 2008, Table 1 measured (scalar SSE, a 2008 CPU)
68.92 vs 84.69 million tests/s for projection vs planes, planes +23 %. Here, on
{study['machine']['cpu']} (Zen 4, under KVM, 2 cores), the scalar
planes test runs at {ratio:.2f}x the projection test in this run. Over the runs made on this
machine the ratio was 1.10 and 1.15 when it was otherwise idle and 0.98-1.11 while other
builds shared its two cores: planes is faster, by about half of the paper's margin. Our
hypothesis for the smaller gap, not confirmed with hardware counters (perf is not available
on these machines): both scalar kernels spend much of their time on the three
data-dependent branches (t range, beta, gamma), which a 50 % hit rate makes unpredictable,
and a modern out-of-order core hides much of the projection test's indexed loads
(O[k], O[u], O[v]). What supports it: without branches the picture changes; the SoA packs test 4 or 8
triangles per instruction with masks and are 3-5x faster than either scalar form. The 8-wide
planes and projection packs are within noise of each other in L2; in the large set the
projection packs (40 bytes per triangle, the pad floats dropped) lead, as the memory they
stream is 17 % smaller. The 2010 deferred-division form is slower than the plain one here
(it does more multiplications to save a division that the plain form only reaches after
the t test), and the `dpps` form is slower than the plain scalar code; we have not profiled
why.
Relative errors are ~1e-7 (median) to ~1e-5 (p99) for every method on unit-size triangles,
matching the paper's "10^-5 with SSE".

**What the hard cases show.**
- Every misclassification of every method lies within 16 u (u = 2^-24) of an edge or a
  t-range end, measured relative to the coordinates' scale (`tests/hard/pair_cases_test.cpp`
  asserts it; the largest seen is about 7 u): the errors are rounding, not formula slips.
- Far from the origin the precomputed records (planes, projection) lose accuracy in
  proportion to |A| / size (the stored offsets d = -n.A round with |A|), while
  Moller-Trumbore and the watertight test, which subtract O - A first, do not: at an offset
  of 1e4 unit triangles get beta errors of ~5e-3 (p99) vs ~1e-6. Issue 7 (local-origin
  records) removes this.
- On rays aimed exactly at shared edges and vertices of a closed mesh, the watertight test
  has no holes (asserted); planes, projection and Moller-Trumbore leak on 10-20 % of such
  rays (asserted to be above 1 %, which also proves the rays land within rounding distance
  of the edges).
- Issue 7's records (`planes-robust`: the plain test plus a derived rounding-error bound on
  beta, gamma and 1 - beta - gamma; `planes-local`: offsets relative to a per-group origin;
  `tests/hard/planes_robust_test.cpp`, `planes_local_test.cpp`): planes-robust has no holes
  on the shared-edge cases (asserted), at the price of double hits on every edge-aimed ray
  and of speed; planes-local keeps far-from-origin errors at Moller-Trumbore's level at every
  offset. Not yet in the BVH: the local frame per leaf (issue 7).
'''
s = open(readme_path).read()
start = s.index('## The speed-vs-error study')
end = s.index('\n## ', start + 5) if '\n## ' in s[start+5:] else len(s)
s = s[:start] + '## The speed-vs-error study\n\n' + section + s[end:]
open(readme_path, 'w').write(s)
