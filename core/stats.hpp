#pragma once
// 95% confidence intervals for comparing policies on the same seeds
// (`swarm compare`, `swarm experiment report`). No dependencies.
#include <cstddef>
#include <vector>

namespace swarm::core {

struct Interval {
  double mean = 0, low = 0, high = 0;
  std::size_t n = 0;
};

// The two-sided 95% quantile of Student's t with `df` degrees of freedom
// (t_{0.975, df}): solved from the exact distribution function up to
// df = 1000, a Cornish–Fisher expansion beyond; tends to 1.959964. Throws
// for df = 0.
double student_t95(std::size_t df);

// mean ± t_{0.975, n−1} · s / √n with the sample standard deviation s;
// [mean, mean] for one value. Throws std::invalid_argument when empty.
Interval mean_interval(const std::vector<double>& values);

// Wilson's score interval of a success rate (z = 1.959964), which stays
// inside [0, 1] and is not degenerate at 0 or n successes.
Interval wilson_interval(std::size_t successes, std::size_t n);

// The paired difference `treatment − baseline`, seed by seed: mean_interval
// of the differences. Throws unless both have the same, non-zero length.
Interval paired_difference(const std::vector<double>& baseline, const std::vector<double>& treatment);

// The two-sided p-value of the paired t-test behind a paired_difference
// interval (mean, its 95% bounds, n pairs): t = mean / se with se recovered
// from the interval's half-width. 1 for a difference of exactly 0 with no
// spread, 0 for a non-zero one with none; NaN for fewer than two pairs.
double paired_p_value(const Interval& difference);

// Multiple comparisons (NaN p-values are not of the family and stay NaN):
// Holm–Bonferroni's step-down adjusted p-values (reject where < α: the
// family-wise error rate at α) and Benjamini–Hochberg's step-up ones
// (q-values: the expected share of false discoveries among the rejections at α).
std::vector<double> holm_adjusted(const std::vector<double>& p);
std::vector<double> benjamini_hochberg_adjusted(const std::vector<double>& p);

// The q-quantile (0 ≤ q ≤ 1) with linear interpolation between order
// statistics: x[(n−1)q] (numpy's default). Throws when empty or q is outside.
double quantile(std::vector<double> values, double q);

// Interquartile range, quantile(0.75) − quantile(0.25): Table 5's spread of
// the reward over the final 10% of training, pooled across seeds.
double interquartile_range(const std::vector<double>& values);

// Table 5's AUC: the area under `values` against `steps` (trapezoids between
// the points, ascending steps), divided by the last step, the run's total
// training steps; a mean reward level per step. Throws when the lengths
// differ, there are fewer than two points, or the steps do not ascend.
double normalised_auc(const std::vector<double>& steps, const std::vector<double>& values);

}  // namespace swarm::core
