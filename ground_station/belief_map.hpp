#pragma once
// The global belief map of MODEL.md §3: one mass function per cell.
//
// Decay discounts every cell every step. Doing that eagerly costs O(L²) per step,
// so the map stores (m_T, m_N) divided by a common scale and decays by scaling
// that one number; m_U is always 1 − m_T − m_N. Reads and writes convert, so
// callers only ever see true masses.
#include <Eigen/Core>
#include <cstdint>

#include "ground_station/entropy.hpp"
#include "ground_station/mass.hpp"

namespace swarm::gs {

class BeliefMap {
 public:
  explicit BeliefMap(int cells = 0);

  void reset();  // every cell to ignorance (0, 0, 1)
  int cells() const { return static_cast<int>(t_.size()); }

  Mass at(int cell) const noexcept {
    const double t = scale_ * t_[cell];
    const double n = scale_ * n_[cell];
    const double u = 1.0 - t - n;
    return {t, n, u > 0.0 ? u : 0.0};
  }
  void set(int cell, const Mass& m) noexcept {
    t_[cell] = m.t * inverse_scale_;
    n_[cell] = m.n * inverse_scale_;
  }

  // Dempster-combines evidence into a cell; returns false on total conflict
  // (the cell is left unchanged). A ledger, when given, records the change for
  // the entropy gain.
  bool fuse(int cell, const Mass& evidence, GainLedger* ledger = nullptr) noexcept {
    const Mass before = at(cell);
    const Combination combined = combine(before, evidence);
    if (combined.total_conflict) return false;
    set(cell, combined.mass);
    if (ledger) ledger->record(before, combined.mass);
    return true;
  }

  // Discounts every cell by w (MODEL.md §3, global decay).
  void decay(double w) noexcept;

  void copy_from(const BeliefMap& other);

  // Writes the m_T, m_N and m_U planes (cells() floats each).
  void write_planes(float* t, float* n, float* u) const noexcept;

  // The stored form, for copying a map bit for bit between processes: each
  // cell's (m_T, m_N) divided by the common scale.
  double scale() const noexcept { return scale_; }
  double inverse_scale() const noexcept { return inverse_scale_; }
  double stored_t(int cell) const noexcept { return t_[cell]; }
  double stored_n(int cell) const noexcept { return n_[cell]; }
  void set_stored(int cell, double t, double n) noexcept {
    t_[cell] = t;
    n_[cell] = n;
  }
  // Replaces the whole map; false when `cells` does not match.
  bool assign_stored(double scale, double inverse_scale, const double* t, const double* n, int cells);

  double entropy(int cell) const noexcept { return deng_entropy(at(cell)); }
  std::uint64_t digest() const noexcept;  // of the true masses, bit-exact

 private:
  void fold_scale() noexcept;

  Eigen::ArrayXd t_;
  Eigen::ArrayXd n_;
  double scale_ = 1.0;
  double inverse_scale_ = 1.0;
};

}  // namespace swarm::gs
