#!/usr/bin/env python3
"""The arithmetic of race_table.py on made-up numbers whose answers are known: the slope fit,
the reference share's removal, the efficiency ratio and the agreement test. No renderer runs
(ctest: tripla_peer_race_table_math, well under a second)."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import race_table as rt  # noqa: E402

SPP = [16, 64, 256]


class Slope(unittest.TestCase):
    def test_power_laws(self):
        for k in (0.5, 1.0, 1.5):
            self.assertAlmostEqual(rt.slope(SPP, [3e-2 * s ** -k for s in SPP]), -k, places=12)

    def test_least_squares_through_scatter(self):
        # log values -1 + e, -2 - 2e, -3 + e on x = 0, 1, 2: the fitted line is -1 per step, the
        # scatter (e, -2e, e) having no linear part.
        e = 0.1
        spp = [1, math.e, math.e ** 2]
        self.assertAlmostEqual(rt.slope(spp, [math.exp(-1 + e), math.exp(-2 - 2 * e), math.exp(-3 + e)]), -1.0,
                               places=12)


class ReferenceShare(unittest.TestCase):
    def check(self, c, k, ref_spp):
        truth = [c * s ** -k for s in SPP]
        measured = [t + c * ref_spp ** -k for t in truth]  # the reference's own relMSE added
        corrected, fitted = rt.remove_reference_share(SPP, measured, ref_spp)
        for got, want in zip(corrected, truth):
            self.assertAlmostEqual(got / want, 1.0, places=9)
        self.assertAlmostEqual(fitted, -k, places=9)

    def test_one_over_spp(self):
        # k = 1: cycles_noise.py's x 1 / (1 + s / R) exactly.
        self.check(2e-2, 1.0, 1024)
        measured = [2e-2 / s + 2e-2 / 1024 for s in SPP]
        corrected, _ = rt.remove_reference_share(SPP, measured, 1024)
        for s, m, got in zip(SPP, measured, corrected):
            self.assertAlmostEqual(got, m / (1 + s / 1024), places=15)

    def test_faster_and_slower_than_one_over_spp(self):
        self.check(5e-2, 1.3, 1024)
        self.check(5e-2, 0.8, 4096)

    def test_the_share_is_large_near_the_reference(self):
        # 256 against 512 spp: a third of the measured value is the reference's.
        self.check(1e-1, 1.0, 512)

    def test_one_spp_count(self):
        corrected, fitted = rt.remove_reference_share([64], [2e-3], 64)
        self.assertAlmostEqual(corrected[0], 1e-3)
        self.assertIsNone(fitted)


class Efficiency(unittest.TestCase):
    def test_ratio(self):
        # the peer: twice the error in 1.5x the time -> tripla 3x as efficient
        self.assertAlmostEqual(rt.efficiency(2e-3, 1.5, 1e-3, 1.0), 3.0)
        self.assertAlmostEqual(rt.efficiency(1e-3, 1.0, 1e-3, 4.0), 0.25)

    def test_means_agree(self):
        self.assertTrue(rt.means_agree([1.004, 0.996, 1.0], 0.01))
        self.assertFalse(rt.means_agree([1.004, 0.985, 1.0], 0.01))
        self.assertFalse(rt.means_agree([], 0.01))


if __name__ == '__main__':
    unittest.main()
