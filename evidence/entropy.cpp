#include "evidence/entropy.hpp"

#include <cfloat>
#include <cstdint>
#include <cstring>

namespace swarm::evidence {

namespace {

inline std::uint64_t bits_of(double x) noexcept {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}
inline double double_of(std::uint64_t bits) noexcept {
  double x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

// fdlibm e_log.c coefficients (Sun Microsystems, freely distributable).
constexpr double kLg1 = 6.666666666666735130e-01, kLg2 = 3.999999999940941908e-01,
                 kLg3 = 2.857142874366239149e-01, kLg4 = 2.222219843214978396e-01,
                 kLg5 = 1.818357216161805012e-01, kLg6 = 1.531383769920937332e-01,
                 kLg7 = 1.479819860511658591e-01;
constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
constexpr double kLn3 = 1.0986122886681098;

inline double log_core(double x) noexcept {
  // Shift the exponent so that the mantissa lands in [√2/2, √2).
  std::uint64_t bits = bits_of(x) + ((0x3ff00000ULL - 0x3fe6a09eULL) << 32);
  // The exponent k as a double without an integer conversion: 2^52 + e − 2^52.
  const double k = double_of((bits >> 52) | 0x4330000000000000ULL) - (4503599627370496.0 + 1023.0);
  bits = (bits & 0x000fffffffffffffULL) + (0x3fe6a09eULL << 32);
  const double f = double_of(bits) - 1.0;
  const double hfsq = 0.5 * f * f;
  const double s = f / (2.0 + f);
  const double z = s * s;
  const double w = z * z;
  const double t1 = w * (kLg2 + w * (kLg4 + w * kLg6));
  const double t2 = z * (kLg1 + w * (kLg3 + w * (kLg5 + w * kLg7)));
  return s * (hfsq + t1 + t2) + k * kLn2Lo - hfsq + f + k * kLn2Hi;
}

}  // namespace

double log_positive(double x) noexcept { return log_core(x); }

namespace {

// Eight lanes of doubles as a GCC vector: the same code compiles to four SSE2,
// two AVX2 or one AVX-512 operation per line in the clones below. Every lane does exactly the IEEE operations of
// log_core (no FMA: the build sets -ffp-contract=off), so all clones give
// bit-identical sums.
typedef double Lanes __attribute__((vector_size(64)));
typedef std::uint64_t LaneBits __attribute__((vector_size(64)));
constexpr std::size_t kLanes = 8;

__attribute__((always_inline)) inline Lanes log_lanes(Lanes x) noexcept {
  LaneBits bits = reinterpret_cast<LaneBits>(x) + ((0x3ff00000ULL - 0x3fe6a09eULL) << 32);
  const Lanes k = reinterpret_cast<Lanes>((bits >> 52) | 0x4330000000000000ULL) - (4503599627370496.0 + 1023.0);
  bits = (bits & 0x000fffffffffffffULL) + (0x3fe6a09eULL << 32);
  const Lanes f = reinterpret_cast<Lanes>(bits) - 1.0;
  const Lanes hfsq = 0.5 * f * f;
  const Lanes s = f / (2.0 + f);
  const Lanes z = s * s;
  const Lanes w = z * z;
  const Lanes t1 = w * (kLg2 + w * (kLg4 + w * kLg6));
  const Lanes t2 = z * (kLg1 + w * (kLg3 + w * (kLg5 + w * kLg7)));
  return s * (hfsq + t1 + t2) + k * kLn2Lo - hfsq + f + k * kLn2Hi;
}

__attribute__((always_inline)) inline Lanes xlogx_lanes(Lanes x) noexcept {
  // Zero and subnormal values are evaluated at DBL_MIN: 0·ln(DBL_MIN) is exactly
  // (minus) zero and a subnormal's term is below 1e-305 in magnitude.
  const Lanes floor = Lanes{} + DBL_MIN;
  return x * log_lanes(x > floor ? x : floor);
}

}  // namespace

__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) double sum_xlogx(const double* values, std::size_t n) noexcept {
  Lanes sum = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    Lanes x;
    std::memcpy(&x, values + i, sizeof x);
    sum += xlogx_lanes(x);
  }
  if (i < n) {  // the tail, padded with zeros, which add nothing
    Lanes x = {};
    std::memcpy(&x, values + i, (n - i) * sizeof(double));
    sum += xlogx_lanes(x);
  }
  return ((sum[0] + sum[1]) + (sum[2] + sum[3])) + ((sum[4] + sum[5]) + (sum[6] + sum[7]));
}

GainLedger::GainLedger(std::size_t capacity)
    : capacity_(capacity), before_(3 * capacity), after_(3 * capacity) {}

void GainLedger::clear() noexcept {
  count_ = 0;
  flushed_ = 0.0;
}

void GainLedger::flush() noexcept {
  // E(m) = −Σ x ln x + m_U ln 3, so the gain is S(after) − S(before) + ln 3·Δu.
  double u_change = 0.0;
  for (std::size_t i = 0; i < count_; ++i) u_change += before_[3 * i + 2] - after_[3 * i + 2];
  flushed_ += sum_xlogx(after_.data(), 3 * count_) - sum_xlogx(before_.data(), 3 * count_) + kLn3 * u_change;
  count_ = 0;
}

double GainLedger::gain() noexcept {
  flush();
  return flushed_;
}

}  // namespace swarm::evidence
