#!/usr/bin/python3
"""scripts/seed_report.py's estimators on hand-worked data (ctest analysis.seed_report): the
interquartile mean, the probability of improvement, and the two-stage bootstrap with a fixed
generator."""
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import seed_report as sr  # noqa: E402


class Estimators(unittest.TestCase):
    def test_iqm(self):
        # Five runs: 25% of 5 is cut to 1 from each end, the middle three averaged.
        self.assertAlmostEqual(sr.iqm([0.9, 0.1, 0.5, 1.0, 0.6]), (0.5 + 0.6 + 0.9) / 3)
        # Four runs: one from each end; eight: two from each end.
        self.assertAlmostEqual(sr.iqm([4, 1, 3, 2]), 2.5)
        self.assertAlmostEqual(sr.iqm([1, 2, 3, 4, 5, 6, 7, 100]), 4.5)
        # Robust to one wild run, unlike the mean.
        self.assertAlmostEqual(sr.iqm([0.8, 0.8, 0.8, 0.8, 0.0]), 0.8)

    def test_probability_of_improvement(self):
        # X = (3, 5), Y = (4, 4): 5 beats both, 3 neither: 2 of 4.
        self.assertAlmostEqual(sr.probability_of_improvement([3, 5], [4, 4]), 0.5)
        # Ties count a half: (1, 2) against (2): 0 + 0.5 over 2.
        self.assertAlmostEqual(sr.probability_of_improvement([1, 2], [2]), 0.25)
        self.assertAlmostEqual(sr.probability_of_improvement([9], [1, 2, 3]), 1.0)

    def test_bootstrap(self):
        runs = [np.array([1.0, 0.0, 1.0, 1.0]), np.array([0.0, 0.0, 1.0, 0.0]), np.array([1.0, 1.0, 1.0, 1.0])]
        a = sr.bootstrap(runs, lambda s: float(np.mean(s)), np.random.default_rng(0), replicates=500)
        b = sr.bootstrap(runs, lambda s: float(np.mean(s)), np.random.default_rng(0), replicates=500)
        self.assertTrue(np.array_equal(a, b))  # a fixed generator: the same replicates
        low, high = sr.interval(a)
        self.assertLess(low, np.mean(sr.run_scores(runs)))
        self.assertGreater(high, np.mean(sr.run_scores(runs)))
        # Every run the same and constant within: no spread at all.
        same = [np.array([0.5, 0.5])] * 3
        self.assertEqual(sr.interval(sr.bootstrap(same, sr.iqm, np.random.default_rng(1), replicates=100)), (0.5, 0.5))
        # P(X > Y) of runs that never overlap is 1 in every replicate.
        apart = sr.bootstrap_improvement([np.array([1.0, 1.0])] * 2, [np.array([0.0, 0.0])] * 3,
                                         np.random.default_rng(2), replicates=100)
        self.assertTrue(np.all(apart == 1.0))


if __name__ == "__main__":
    unittest.main()
