#!/usr/bin/python3
"""scripts/freshness_report.py's statistics on hand-worked data (ctest
analysis.freshness_report): Wilson's interval, the paired difference, targets
found by step t, and the choice of η on the validation seeds."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import freshness_report as fr  # noqa: E402


def episodes(successes, verified=None):
    verified = verified or [3] * len(successes)
    return {seed: {"success": float(s), "verified": float(v), "by100": 0.0, "by200": 0.0, "length": 80.0,
                   "false_claims": 0.0} for seed, (s, v) in enumerate(zip(successes, verified))}


class Statistics(unittest.TestCase):
    def test_wilson(self):
        # 8 of 10: centre (0.8 + 1.92/10)/(1 + 3.84/10), the textbook [0.490, 0.943].
        low, high = fr.wilson(8, 10)
        self.assertAlmostEqual(low, 0.4901625, places=6)
        self.assertAlmostEqual(high, 0.9433178, places=6)
        self.assertTrue(all(math.isnan(x) for x in fr.wilson(0, 0)))

    def test_paired_difference(self):
        # Differences 1, 0, 1, 0: mean 0.5, sd 0.57735, t(0.975, 3) = 3.182446.
        a, b = episodes([1, 1, 1, 0]), episodes([0, 1, 0, 0])
        mean, low, high = fr.paired(a, b, "success")
        half = 3.182446305284263 * 0.5773502691896258 / 2
        self.assertAlmostEqual(mean, 0.5)
        self.assertAlmostEqual(low, 0.5 - half)
        self.assertAlmostEqual(high, 0.5 + half)
        # Only the seeds both have are paired.
        del b[3]
        self.assertAlmostEqual(fr.paired(a, b, "success")[0], 2 / 3)

    def test_targets_by_step(self):
        values = fr.episode_values({"success": False, "verified": 3, "length": 300, "false_claims": 4,
                                    "verified_at": [40, 100, 100, 250]})
        self.assertEqual(values["by100"], 3.0)
        self.assertEqual(values["by200"], 3.0)
        self.assertEqual(values["success"], 0.0)

    def test_best_eta_is_chosen_on_validation(self):
        data = {
            ("validation", "urban", "none", 0.3, "cg"): episodes([1, 0, 0, 0]),
            ("validation", "urban", "eta0.05", 0.3, "cg"): episodes([1, 1, 0, 0]),
            ("validation", "urban", "eta0.5", 0.3, "cg"): episodes([1, 1, 0, 0], [3, 3, 3, 4]),
            ("validation", "urban", "law", 0.3, "cg"): episodes([1, 1, 1, 1]),  # not an η
            ("test", "urban", "eta0.05", 0.3, "cg"): episodes([1, 1, 1, 1]),   # not the split chosen on
        }
        # eta0.05 and eta0.5 tie on success; eta0.5 found one target more.
        self.assertEqual(fr.best_eta(data, "urban", 0.3, "cg"), "eta0.5")
        del data[("validation", "urban", "eta0.5", 0.3, "cg")]
        self.assertEqual(fr.best_eta(data, "urban", 0.3, "cg"), "eta0.05")
        self.assertIsNone(fr.best_eta(data, "default", 0.3, "cg"))

    def test_rules(self):
        self.assertEqual(fr.eta_of("none"), 0.0)
        self.assertEqual(fr.eta_of("eta0.2"), 0.2)
        self.assertIsNone(fr.eta_of("law_fused"))


if __name__ == "__main__":
    unittest.main()
