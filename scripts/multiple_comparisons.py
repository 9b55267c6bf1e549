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


class Family:
    """One table's (or study's) paired comparisons, adjusted together.

    add_test(test) takes a (mean, low, high, p) of paired_test and returns its index;
    text(index) is then its interval with its marks. add(a, b) tests a − b (two
    {seed: value} maps, paired by seed) and returns a token to put where the comparison
    is shown; once every comparison is added, marked(text) replaces each token by its
    marks. A mark is " H" where the comparison survives Holm–Bonferroni at 0.05, " B"
    where it survives Benjamini–Hochberg at 0.05 (both: " HB"), nothing otherwise.
    """

    def __init__(self, alpha=0.05):
        self.alpha = alpha
        self.tests = []

    def add_test(self, test):
        self.tests.append(tuple(test))
        return len(self.tests) - 1

    def add(self, a, b):
        seeds = sorted(set(a) & set(b))
        return f"⟦{self.add_test(paired_test([a[s] for s in seeds], [b[s] for s in seeds]))}⟧"

    def p_values(self):
        return [t[3] for t in self.tests]

    def adjusted(self):
        """(Holm's adjusted p-values, Benjamini–Hochberg's), in the order added."""
        p = self.p_values()
        return holm(p), benjamini_hochberg(p)

    def size(self):
        return sum(1 for p in self.p_values() if not math.isnan(p))

    def survivors(self):
        """(surviving Holm, surviving Benjamini–Hochberg)."""
        holm_p, bh_p = self.adjusted()
        return sum(1 for p in holm_p if p < self.alpha), sum(1 for p in bh_p if p < self.alpha)

    def marks(self, index, adjusted=None):
        holm_p, bh_p = adjusted or self.adjusted()
        marks = ("H" if holm_p[index] < self.alpha else "") + ("B" if bh_p[index] < self.alpha else "")
        return f" {marks}" if marks else ""

    def text(self, index, adjusted=None):
        """The comparison's mean and 95% interval, signed, with its marks; a dash without data."""
        mean, low, high, _ = self.tests[index]
        if math.isnan(mean):
            return "—"
        return f"{mean:+.3f} [{low:+.3f}, {high:+.3f}]" + self.marks(index, adjusted)

    def marked(self, text):
        adjusted = self.adjusted()
        for i in range(len(self.tests)):
            text = text.replace(f"⟦{i}⟧", self.marks(i, adjusted))
        return text

    def statement(self):
        holm_n, bh_n = self.survivors()
        return (f"{self.size()} paired comparisons, one family: **{holm_n} survive Holm–Bonferroni** at 0.05 "
                f"(marked H: is there any effect), {bh_n} survive Benjamini–Hochberg at 0.05 (marked B: a 5% "
                f"rate of false discoveries).")
