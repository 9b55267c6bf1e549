#!/usr/bin/python3
"""scripts/multiple_comparisons.py on hand-worked p-values (ctest analysis.multiple_comparisons):
Holm's step-down and Benjamini–Hochberg's step-up adjustments, and the paired t-test."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import multiple_comparisons as mc  # noqa: E402


class Corrections(unittest.TestCase):
    def test_holm(self):
        # Sorted 0.01, 0.02, 0.03, 0.04 (m = 4): 4·0.01, 3·0.02, 2·0.03 → 0.06 (monotone), 1·0.04 → 0.06.
        adjusted = mc.holm([0.03, 0.01, 0.04, 0.02])
        for got, want in zip(adjusted, [0.06, 0.04, 0.06, 0.06]):
            self.assertAlmostEqual(got, want)
        # At 0.05 only the smallest survives.
        self.assertEqual([p < 0.05 for p in adjusted], [False, True, False, False])

    def test_benjamini_hochberg(self):
        # Sorted 0.01, 0.02, 0.03, 0.04: ·4/1, ·4/2, ·4/3, ·4/4 = 0.04 each; all four survive at 0.05.
        q = mc.benjamini_hochberg([0.03, 0.01, 0.04, 0.02])
        for got in q:
            self.assertAlmostEqual(got, 0.04)
        # The step-up keeps q monotone: 0.001, 0.2, 0.21 → 0.003, 0.21, 0.21.
        for got, want in zip(mc.benjamini_hochberg([0.001, 0.2, 0.21]), [0.003, 0.21, 0.21]):
            self.assertAlmostEqual(got, want)

    def test_nan_is_not_in_the_family(self):
        adjusted = mc.holm([0.01, math.nan, 0.02])
        self.assertAlmostEqual(adjusted[0], 0.02)
        self.assertTrue(math.isnan(adjusted[1]))
        self.assertAlmostEqual(adjusted[2], 0.02)

    def test_paired_test(self):
        # Differences 1, 0, 1, 0: mean 0.5, sd 0.57735, t = 1.7320508 on 3 df: p = 0.18169.
        mean, low, high, p = mc.paired_test([1, 1, 1, 0], [0, 1, 0, 0])
        self.assertAlmostEqual(mean, 0.5)
        self.assertAlmostEqual(high - mean, 3.182446305 * 0.5773503 / 2, places=6)
        self.assertAlmostEqual(p, 0.1816901, places=6)
        # Pairs with a NaN are left out; a constant difference is certain.
        self.assertEqual(mc.paired_test([1, math.nan, 2], [0, 0, 1])[3], 0.0)
        self.assertTrue(math.isnan(mc.paired_test([1], [0])[0]))


if __name__ == "__main__":
    unittest.main()
