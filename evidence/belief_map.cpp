#include "evidence/belief_map.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <stdexcept>

#include "core/digest.hpp"

namespace swarm::evidence {

namespace {
// Below this the stored values would grow towards overflow; fold the scale in.
constexpr double kSmallestScale = 1e-200;

// Scales one plane by `factor` through its scale; below kSmallestScale the
// scale is folded into the stored values (which then underflow to 0 rather
// than the stored values growing towards overflow).
// Returns whether it folded.
bool age_plane(Eigen::ArrayXd& plane, double& scale, double& inverse_scale, double factor) noexcept {
  scale *= factor;
  const bool fold = scale < kSmallestScale;
  if (fold) {
    plane *= scale;
    scale = 1.0;
  }
  inverse_scale = 1.0 / scale;
  return fold;
}

}  // namespace

BeliefMap::BeliefMap(int cells, BeliefModel model)
    : model_(model), t_(Eigen::ArrayXd::Zero(cells)), n_(Eigen::ArrayXd::Zero(cells)) {}

void BeliefMap::reset() {
  t_.setZero();
  n_.setZero();
  scale_t_ = inverse_scale_t_ = scale_n_ = inverse_scale_n_ = 1.0;
}

void BeliefMap::age(AgeStep step) noexcept {
  const bool folded_t = age_plane(t_, scale_t_, inverse_scale_t_, step.t);
  const bool folded_n = age_plane(n_, scale_n_, inverse_scale_n_, step.n);
  folds_ += (folded_t || folded_n) ? 1 : 0;
}

void BeliefMap::predict(const Prediction& prediction) {
  if (!prediction.active()) return;
  if (model_.weights) throw std::logic_error("belief.prediction cannot mix a map of weights of evidence (belief.ageing motion)");
  // A cell certainly without a target: m_T = 0 and m_N = 1; on a Bayesian map p = 0.
  if (model_.bayes) {
    prediction.apply(t_, -model_.prior * inverse_scale_t_);  // p − prior, stored; its N plane is unused
    return;
  }
  prediction.apply(t_, 0.0);
  prediction.apply(n_, inverse_scale_n_);
}

void BeliefMap::copy_from(const BeliefMap& other) {
  model_ = other.model_;
  t_ = other.t_;
  n_ = other.n_;
  scale_t_ = other.scale_t_;
  inverse_scale_t_ = other.inverse_scale_t_;
  scale_n_ = other.scale_n_;
  inverse_scale_n_ = other.inverse_scale_n_;
}

void BeliefMap::write_planes(float* planes) const noexcept {
  const Eigen::Index count = t_.size();
  if (model_.bayes) {
    Eigen::Map<Eigen::ArrayXf>(planes, count) = (model_.prior + t_ * scale_t_).max(0.0).min(1.0).cast<float>();
    return;
  }
  if (model_.weights) {  // mass_of (mass.hpp) on every cell at once, in float as the planes are
    const Eigen::ArrayXf w_t = (t_ * scale_t_).cast<float>(), w_n = (n_ * scale_n_).cast<float>();
    const Eigen::ArrayXf x = w_t.min(w_n), y = w_t.max(w_n);
    const Eigen::ArrayXf ratio = (x - y).exp(), keep_y = (-y).exp();
    const Eigen::ArrayXf inverse = (1.0f + ratio - keep_y).inverse();
    const Eigen::ArrayXf smaller = (1.0f - (-x).exp()) * ratio * inverse, larger = (1.0f - keep_y) * inverse;
    Eigen::Map<Eigen::ArrayXf> t_plane(planes, count), n_plane(planes + count, count), u_plane(planes + 2 * count, count);
    t_plane = (w_t <= w_n).select(smaller, larger);
    n_plane = (w_t <= w_n).select(larger, smaller);
    u_plane = keep_y * inverse;
    return;
  }
  float* t = planes;
  float* n = planes + count;
  float* u = planes + 2 * count;
  Eigen::Map<Eigen::ArrayXf> t_plane(t, count), n_plane(n, count);
  t_plane = (t_ * scale_t_).cast<float>();
  n_plane = (n_ * scale_n_).cast<float>();
  // m_U = max(1 − m_T − m_N, 0): on each cell the operations of Eigen's
  // (1.0 − t·s_T − n·s_N).max(0.0), which Eigen left scalar (three quarters of
  // the planes' time) and the compiler will not vectorise either (a branch it
  // may not remove under IEEE exceptions); SSE2's maxpd gives the same bits,
  // since 1 − a − b is never −0 or NaN here.
  const double* t_raw = t_.data();
  const double* n_raw = n_.data();
  const double scale_t = scale_t_, scale_n = scale_n_;
  Eigen::Index cell = 0;
#if defined(__SSE2__)
  const __m128d one = _mm_set1_pd(1.0), zero = _mm_setzero_pd();
  const __m128d by_t = _mm_set1_pd(scale_t), by_n = _mm_set1_pd(scale_n);
  for (; cell + 2 <= count; cell += 2) {
    const __m128d left = _mm_sub_pd(_mm_sub_pd(one, _mm_mul_pd(_mm_loadu_pd(t_raw + cell), by_t)),
                                    _mm_mul_pd(_mm_loadu_pd(n_raw + cell), by_n));
    _mm_storel_pi(reinterpret_cast<__m64*>(u + cell), _mm_cvtpd_ps(_mm_max_pd(left, zero)));
  }
#endif
  for (; cell < count; ++cell) {
    const double left = 1.0 - t_raw[cell] * scale_t - n_raw[cell] * scale_n;
    u[cell] = static_cast<float>(left > 0.0 ? left : 0.0);
  }
}

std::uint64_t BeliefMap::digest() const noexcept {
  core::Digest digest;
  for (int cell = 0; cell < cells(); ++cell) {
    const Mass m = at(cell);
    digest.add(m.t);
    digest.add(m.n);
    digest.add(m.u);
  }
  return digest.value();
}

}  // namespace swarm::evidence
