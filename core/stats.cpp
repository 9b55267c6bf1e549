#include "core/stats.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace swarm::core {

namespace {

constexpr double kZ975 = 1.959963984540054;  // Φ⁻¹(0.975)
constexpr double kPi = 3.14159265358979323846;

// P(|T| < t) for Student's t with integer df (Abramowitz & Stegun 26.7.3–4):
// a finite series in cos²θ, θ = atan(t/√df).
double t_central_probability(double t, std::size_t df) {
  const double theta = std::atan(t / std::sqrt(static_cast<double>(df)));
  const double s = std::sin(theta), c2 = std::cos(theta) * std::cos(theta);
  double term = 1, series = 1;
  if (df % 2 == 0) {
    for (std::size_t k = 2; k + 2 <= df; k += 2) {
      term *= c2 * static_cast<double>(k - 1) / static_cast<double>(k);
      series += term;
    }
    return s * series;
  }
  if (df == 1) return 2 * theta / kPi;
  for (std::size_t k = 3; k + 2 <= df; k += 2) {
    term *= c2 * static_cast<double>(k - 1) / static_cast<double>(k);
    series += term;
  }
  return 2 / kPi * (theta + s * std::cos(theta) * series);
}

// Cornish–Fisher expansion of t in powers of 1/df around the normal quantile
// (Abramowitz & Stegun 26.7.5); within 1e-10 of t for df > 1000.
double t95_expansion(std::size_t df) {
  const double z = kZ975, v = static_cast<double>(df);
  const double z2 = z * z, z3 = z2 * z, z5 = z3 * z2, z7 = z5 * z2, z9 = z7 * z2;
  const double g1 = (z3 + z) / 4;
  const double g2 = (5 * z5 + 16 * z3 + 3 * z) / 96;
  const double g3 = (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / 384;
  const double g4 = (79 * z9 + 776 * z7 + 1482 * z5 - 1920 * z3 - 945 * z) / 92160;
  return z + g1 / v + g2 / (v * v) + g3 / (v * v * v) + g4 / (v * v * v * v);
}

}  // namespace

double student_t95(std::size_t df) {
  if (df == 0) throw std::invalid_argument("Student's t needs at least one degree of freedom");
  if (df > 1000) return t95_expansion(df);
  double low = kZ975, high = 13.0;  // t_{0.975} lies in [1.96, 12.71] for every df ≥ 1
  for (int i = 0; i < 100 && high - low > 1e-13; ++i) {
    const double mid = 0.5 * (low + high);
    (t_central_probability(mid, df) < 0.95 ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

Interval mean_interval(const std::vector<double>& values) {
  if (values.empty()) throw std::invalid_argument("an interval needs at least one value");
  Interval out;
  out.n = values.size();
  double sum = 0;
  for (double v : values) sum += v;
  out.mean = sum / static_cast<double>(out.n);
  if (out.n == 1) {
    out.low = out.high = out.mean;
    return out;
  }
  double squares = 0;
  for (double v : values) squares += (v - out.mean) * (v - out.mean);
  const double sd = std::sqrt(squares / static_cast<double>(out.n - 1));
  const double half = student_t95(out.n - 1) * sd / std::sqrt(static_cast<double>(out.n));
  out.low = out.mean - half;
  out.high = out.mean + half;
  return out;
}

Interval wilson_interval(std::size_t successes, std::size_t n) {
  if (n == 0) throw std::invalid_argument("a success rate needs at least one trial");
  if (successes > n)
    throw std::invalid_argument(std::to_string(successes) + " successes out of " + std::to_string(n) + " trials");
  const double z2 = kZ975 * kZ975, trials = static_cast<double>(n);
  const double p = static_cast<double>(successes) / trials;
  const double centre = (p + z2 / (2 * trials)) / (1 + z2 / trials);
  const double half = kZ975 * std::sqrt(p * (1 - p) / trials + z2 / (4 * trials * trials)) / (1 + z2 / trials);
  return {p, std::max(0.0, centre - half), std::min(1.0, centre + half), n};
}

Interval paired_difference(const std::vector<double>& baseline, const std::vector<double>& treatment) {
  if (baseline.size() != treatment.size())
    throw std::invalid_argument("paired samples differ in length: " + std::to_string(baseline.size()) + " and " +
                                std::to_string(treatment.size()));
  std::vector<double> differences(baseline.size());
  for (std::size_t i = 0; i < baseline.size(); ++i) differences[i] = treatment[i] - baseline[i];
  return mean_interval(differences);
}

double paired_p_value(const Interval& d) {
  if (d.n < 2 || std::isnan(d.mean)) return std::nan("");
  const double half = d.high - d.mean;
  if (!(half > 0.0)) return d.mean == 0.0 ? 1.0 : 0.0;
  const double t = std::fabs(d.mean) / (half / student_t95(d.n - 1));
  const std::size_t df = d.n - 1;
  if (df > 1000) return std::erfc(t / std::sqrt(2.0));
  return std::clamp(1.0 - t_central_probability(t, df), 0.0, 1.0);
}

namespace {
// The indices of the p-values that are numbers, ascending by p (ties by index).
std::vector<std::size_t> ranked(const std::vector<double>& p) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!std::isnan(p[i])) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  return order;
}
}  // namespace

std::vector<double> holm_adjusted(const std::vector<double>& p) {
  const auto order = ranked(p);
  std::vector<double> adjusted(p.size(), std::nan(""));
  double running = 0.0;
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    running = std::max(running, std::min(1.0, static_cast<double>(order.size() - rank) * p[order[rank]]));
    adjusted[order[rank]] = running;
  }
  return adjusted;
}

std::vector<double> benjamini_hochberg_adjusted(const std::vector<double>& p) {
  const auto order = ranked(p);
  std::vector<double> adjusted(p.size(), std::nan(""));
  double running = 1.0;
  const double m = static_cast<double>(order.size());
  for (std::size_t rank = order.size(); rank-- > 0;) {
    running = std::min(running, p[order[rank]] * m / static_cast<double>(rank + 1));
    adjusted[order[rank]] = running;
  }
  return adjusted;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("quantile of no values");
  if (!(q >= 0.0 && q <= 1.0)) throw std::invalid_argument("quantile: q must be in [0, 1]");
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] + fraction * (values[above] - values[below]);
}

double interquartile_range(const std::vector<double>& values) {
  return quantile(values, 0.75) - quantile(values, 0.25);
}

double normalised_auc(const std::vector<double>& steps, const std::vector<double>& values) {
  if (steps.size() != values.size()) throw std::invalid_argument("normalised_auc: steps and values differ in length");
  if (steps.size() < 2) throw std::invalid_argument("normalised_auc needs at least two points");
  double area = 0.0;
  for (std::size_t i = 1; i < steps.size(); ++i) {
    if (!(steps[i] > steps[i - 1])) throw std::invalid_argument("normalised_auc: steps must ascend");
    area += 0.5 * (values[i] + values[i - 1]) * (steps[i] - steps[i - 1]);
  }
  return area / steps.back();
}

}  // namespace swarm::core
