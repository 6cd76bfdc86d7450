#!/usr/bin/env python3
"""Fits the float polynomials of core/math/poly_trig.h: minimax in relative error by
Lawson's iteratively reweighted least squares (Lawson 1961; Rice and Usow 1968), in double,
on a dense grid of the reduced argument, then rounds the coefficients to float and reports
the float evaluation's error (no fused multiply-add, as the build compiles it).

Each function is written as f(x) = x + x z P(z) (or 1 - z/2 + z^2 P(z) for cos), z = x^2, and
P of the given degree is fitted to the remainder. Pure Python (no numpy), about a minute.
Usage: python3 tools/poly_fit/fit_trig.py
"""
import math
import struct


def f32(v):
    return struct.unpack('f', struct.pack('f', v))[0]


def solve(a, b):
    """Gaussian elimination with partial pivoting, small dense systems."""
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(c + 1, n):
            k = m[r][c] / m[c][c]
            for j in range(c, n + 1):
                m[r][j] -= k * m[c][j]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (m[r][n] - sum(m[r][j] * x[j] for j in range(r + 1, n))) / m[r][r]
    return x


def lawson(zs, target, scale, degree, iterations=200):
    """Coefficients c[0..degree] (c[k] multiplies z^k) minimising max |scale (P(z) - target)|."""
    w = [1.0 / len(zs)] * len(zs)
    c = None
    for _ in range(iterations):
        n = degree + 1
        a = [[0.0] * n for _ in range(n)]
        b = [0.0] * n
        for z, t, s, wi in zip(zs, target, scale, w):
            powers = [z ** k for k in range(n)]
            ww = wi * s * s
            for i in range(n):
                b[i] += ww * powers[i] * t
                for j in range(n):
                    a[i][j] += ww * powers[i] * powers[j]
        c = solve(a, b)
        err = [abs(s * (sum(ck * z ** k for k, ck in enumerate(c)) - t)) for z, t, s in zip(zs, target, scale)]
        total = sum(wi * e for wi, e in zip(w, err))
        w = [wi * e / total for wi, e in zip(w, err)]
    return c, max(err)


def horner_f32(c, z):
    """P(z) in float with Horner's rule, highest coefficient first, each step rounded."""
    acc = f32(c[-1])
    for ck in reversed(c[:-1]):
        acc = f32(f32(acc * z) + f32(ck))
    return acc


def ulp(v):
    v = abs(v)
    if v == 0.0:
        return 2.0 ** -149
    e = math.frexp(v)[1]
    return 2.0 ** (e - 24)


def fit_odd(name, fn, hi, degree, samples=4000):
    # f(x) = x + x z P(z): the remainder's relative error in f is z |dP| (f ~ x).
    xs = [hi * (i + 0.5) / samples for i in range(samples)]
    zs = [x * x for x in xs]
    target = [(fn(x) - x) / (x * z) for x, z in zip(xs, zs)]
    c, e = lawson(zs, target, zs, degree)
    cf = [f32(v) for v in c]
    worst = 0.0
    for i in range(20001):
        x = f32(hi * i / 20000) or f32(1e-6)
        z = f32(x * x)
        p = horner_f32(cf, z)
        v = f32(f32(f32(p * z) * x) + x)
        worst = max(worst, abs(v - fn(x)) / ulp(fn(x)))
    print(f'{name}: degree {degree} in z on x in [0, {hi:.6g}], fit rel. error {e:.3g}, float eval max {worst:.2f} ulp')
    for k in reversed(range(len(cf))):
        print(f'    z^{k}: {cf[k]!r}f')


def fit_cos(hi, degree, samples=4000):
    # cos x = 1 - z/2 + z^2 P(z): error in cos (~1) is z^2 |dP|.
    xs = [hi * (i + 0.5) / samples for i in range(samples)]
    zs = [x * x for x in xs]
    target = [(math.cos(x) - 1 + z / 2) / (z * z) for x, z in zip(xs, zs)]
    c, e = lawson(zs, target, [z * z for z in zs], degree)
    cf = [f32(v) for v in c]
    worst = 0.0
    for i in range(20001):
        x = f32(hi * i / 20000)
        z = f32(x * x)
        p = horner_f32(cf, z)
        v = f32(f32(f32(f32(p * z) * z) - f32(0.5 * z)) + 1.0)
        worst = max(worst, abs(v - math.cos(x)) / ulp(math.cos(x)))
    print(f'cos: degree {degree} in z on x in [0, {hi:.6g}], fit abs. error {e:.3g}, float eval max {worst:.2f} ulp')
    for k in reversed(range(len(cf))):
        print(f'    z^{k}: {cf[k]!r}f')


def cody_waite_quarter_pi():
    """pi/4 as p1 + p2 + p3: p1 cut after 8 bits, p2 after 24 bits of the rest's scale, p3
    the rest rounded to float. q p1 and q p2 are exact in float for the even q < 2^13 the
    reduction takes (8 + 14 and 12 + 14 significant bits), so x - q p1 - q p2 loses nothing."""
    q = math.pi / 4
    p1 = math.floor(q * 2 ** 8) / 2 ** 8
    p2 = math.floor((q - p1) * 2 ** 24) / 2 ** 24
    p3 = f32(q - p1 - p2)
    print(f'pi/4 = {p1!r}f + {p2!r}f + {p3!r}f')


if __name__ == '__main__':
    cody_waite_quarter_pi()
    fit_odd('sin', math.sin, math.pi / 4, 2)
    fit_cos(math.pi / 4, 2)
    fit_odd('asin', math.asin, 0.5, 4)
    fit_odd('atan', math.atan, math.tan(math.pi / 8), 3)
