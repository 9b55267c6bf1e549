#!/usr/bin/python3
"""Corrections for many comparisons, for the studies' analysis scripts.

holm(p)                Holm–Bonferroni adjusted p-values: reject where adjusted < α keeps the
                       family-wise error rate ("is there any effect") at α.
benjamini_hochberg(p)  Benjamini–Hochberg adjusted p-values (q-values): reject where q < α keeps
                       the expected share of false discoveries among the rejections at α.
paired_test(a, b)      mean of a − b over paired values, its 95% interval (Student's t) and the
                       two-sided p-value of the paired t-test (1 when every difference is 0).

NaN p-values (a comparison without data) are left NaN and do not count in the family.
"""
import math

from scipy import stats


def _order(pvalues):
    return sorted((p, i) for i, p in enumerate(pvalues) if not math.isnan(p))


def holm(pvalues):
    ranked = _order(pvalues)
    m = len(ranked)
    adjusted = [math.nan] * len(pvalues)
    running = 0.0
    for rank, (p, i) in enumerate(ranked):
        running = max(running, min(1.0, (m - rank) * p))
        adjusted[i] = running
    return adjusted


def benjamini_hochberg(pvalues):
    ranked = _order(pvalues)
    m = len(ranked)
    adjusted = [math.nan] * len(pvalues)
    running = 1.0
    for rank in range(m - 1, -1, -1):
        p, i = ranked[rank]
        running = min(running, p * m / (rank + 1))
        adjusted[i] = running
    return adjusted


def paired_test(a, b):
    """(mean, low, high, p) of a − b; NaN where there are fewer than two pairs."""
    d = [x - y for x, y in zip(a, b) if not (math.isnan(x) or math.isnan(y))]
    n = len(d)
    if n < 2:
        return (math.nan,) * 4
    mean = sum(d) / n
    sd = math.sqrt(sum((x - mean) ** 2 for x in d) / (n - 1))
    if sd == 0.0:
        return mean, mean, mean, 1.0 if mean == 0.0 else 0.0
    half = stats.t.ppf(0.975, n - 1) * sd / math.sqrt(n)
    t = mean / (sd / math.sqrt(n))
    return mean, mean - half, mean + half, float(2 * stats.t.sf(abs(t), n - 1))
