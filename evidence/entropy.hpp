#pragma once
// Deng-entropy gains in bulk. Every fusion of a step changes a cell's entropy,
// and the reward needs the sum of those changes: six logarithms per fusion,
// which would dominate a step. The ledger records the masses instead and
// evaluates all the logarithms in one vectorisable pass.
#include <cstddef>
#include <vector>

#include "evidence/mass.hpp"

namespace swarm::evidence {

// Natural logarithm of a positive normal double, within 1 ulp of std::log:
// fdlibm's argument reduction to [√2/2, √2] and its degree-14 polynomial,
// written without branches or tables so that loops over it vectorise.
double log_positive(double x) noexcept;

// Σ x·ln x over n values in [0, 1], with 0·ln 0 = 0.
double sum_xlogx(const double* values, std::size_t n) noexcept;

class GainLedger {
 public:
  explicit GainLedger(std::size_t capacity = 4096);

  void clear() noexcept;
  // One fusion changed a cell from `before` to `after`.
  void record(const Mass& before, const Mass& after) noexcept {
    if (count_ == capacity_) flush();
    double* b = &before_[3 * count_];
    double* a = &after_[3 * count_];
    b[0] = before.t, b[1] = before.n, b[2] = before.u;
    a[0] = after.t, a[1] = after.n, a[2] = after.u;
    ++count_;
  }
  // Σ E(before) − E(after) over every recorded fusion.
  double gain() noexcept;

 private:
  void flush() noexcept;

  std::size_t capacity_;
  std::size_t count_ = 0;
  std::vector<double> before_, after_;
  double flushed_ = 0.0;
};

}  // namespace swarm::evidence
