#include "solver/rwm/normal_batch.hpp"

#include <cmath>
#include <cstring>

namespace rwmi {
namespace {

constexpr std::uint32_t kPhiloxM0 = 0xD2511F53u, kPhiloxM1 = 0xCD9E8D57u;
constexpr std::uint32_t kPhiloxW0 = 0x9E3779B9u, kPhiloxW1 = 0xBB67AE85u;
constexpr int kPhiloxRounds = 10;
constexpr int kB = kNormalBatch;

// log(u), u in (0, 1] and normal: u = 2^e m with m in [1/sqrt2, sqrt2), log m = 2 atanh(s),
// s = (m - 1)/(m + 1), |s| <= 0.1716, s^2 <= 0.0295. The odd series 2 sum s^(2k+1)/(2k+1)
// truncated after s^19 has relative error < s^20 / 21 ~ 1e-16; ln 2 is split so that e ln2_hi
// is exact.
inline double log_unit_inline(double u) {
  std::uint64_t bits;
  std::memcpy(&bits, &u, sizeof bits);
  std::int64_t e = static_cast<std::int64_t>(bits >> 52) - 1023;
  const std::uint64_t mbits = (bits & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull;
  double m;
  std::memcpy(&m, &mbits, sizeof m);
  const bool big = m > 1.4142135623730951;
  m = big ? 0.5 * m : m;
  e = big ? e + 1 : e;
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double p = 1.0 / 19.0;
  p = p * s2 + 1.0 / 17.0;
  p = p * s2 + 1.0 / 15.0;
  p = p * s2 + 1.0 / 13.0;
  p = p * s2 + 1.0 / 11.0;
  p = p * s2 + 1.0 / 9.0;
  p = p * s2 + 1.0 / 7.0;
  p = p * s2 + 1.0 / 5.0;
  p = p * s2 + 1.0 / 3.0;
  const double log_m = 2.0 * s + 2.0 * s * s2 * p;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 32 significant bits: e * hi exact
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double ed = static_cast<double>(e);
  return ed * kLn2Hi + (ed * kLn2Lo + log_m);
}

// sin and cos of 2 pi v, v in [0, 1): v = q/4 + f with q = round(4 v), |f| <= 1/8 exactly, so
// theta = 2 pi f is in [-pi/4, pi/4] with no argument-reduction error; Taylor series to
// theta^15 (sin) and theta^16 (cos) leave < 5e-17; the quadrant q mod 4 rotates the result.
inline void sincos_turns_inline(double v, double& s_out, double& c_out) {
  // 4 v + 0.5 > 0, so truncation is floor (and vectorises, unlike std::floor under the
  // default -ftrapping-math).
  const double q = static_cast<double>(static_cast<std::int32_t>(4.0 * v + 0.5));
  const double f = v - 0.25 * q;
  const double t = 6.283185307179586 * f;
  const double t2 = t * t;
  double ps = -1.0 / 1307674368000.0;  // -1/15!
  ps = ps * t2 + 1.0 / 6227020800.0;
  ps = ps * t2 - 1.0 / 39916800.0;
  ps = ps * t2 + 1.0 / 362880.0;
  ps = ps * t2 - 1.0 / 5040.0;
  ps = ps * t2 + 1.0 / 120.0;
  ps = ps * t2 - 1.0 / 6.0;
  const double sn = t + t * t2 * ps;
  double pc = 1.0 / 20922789888000.0;  // 1/16!
  pc = pc * t2 - 1.0 / 87178291200.0;
  pc = pc * t2 + 1.0 / 479001600.0;
  pc = pc * t2 - 1.0 / 3628800.0;
  pc = pc * t2 + 1.0 / 40320.0;
  pc = pc * t2 - 1.0 / 720.0;
  pc = pc * t2 + 1.0 / 24.0;
  pc = pc * t2 - 0.5;
  const double cs = 1.0 + t2 * pc;
  const int quadrant = static_cast<int>(q) & 3;
  const bool swap = (quadrant & 1) != 0;
  const double c0 = swap ? sn : cs;
  const double s0 = swap ? cs : sn;
  c_out = (quadrant == 1 || quadrant == 2) ? -c0 : c0;
  s_out = (quadrant & 2) ? -s0 : s0;
}

}  // namespace

double fast_log_unit(double u) {
  return log_unit_inline(u);
}
void fast_sincos_turns(double v, double& s, double& c) {
  sincos_turns_inline(v, s, c);
}

namespace {

// Philox4x32-10 of one lane, written so that a loop over lanes vectorises (the round loop has a
// constant trip count and is unrolled first).
inline void philox_lane(std::uint32_t k0, std::uint32_t k1, std::uint32_t& c0, std::uint32_t& c1,
                        std::uint32_t& c2, std::uint32_t& c3) {
  for (int round = 0; round < kPhiloxRounds; ++round) {
    const std::uint64_t p0 = static_cast<std::uint64_t>(kPhiloxM0) * c0;
    const std::uint64_t p1 = static_cast<std::uint64_t>(kPhiloxM1) * c2;
    const std::uint32_t n0 = static_cast<std::uint32_t>(p1 >> 32) ^ c1 ^ k0;
    const std::uint32_t n1 = static_cast<std::uint32_t>(p1);
    const std::uint32_t n2 = static_cast<std::uint32_t>(p0 >> 32) ^ c3 ^ k1;
    const std::uint32_t n3 = static_cast<std::uint32_t>(p0);
    c0 = n0;
    c1 = n1;
    c2 = n2;
    c3 = n3;
    k0 += kPhiloxW0;
    k1 += kPhiloxW1;
  }
}

}  // namespace

void philox_words_batch(std::uint64_t seed, const std::uint64_t* ids, std::uint64_t counter,
                        std::uint32_t words[4][kNormalBatch]) {
  const std::uint32_t k0 = static_cast<std::uint32_t>(seed);
  const std::uint32_t k1 = static_cast<std::uint32_t>(seed >> 32);
  const std::uint32_t t0 = static_cast<std::uint32_t>(counter);
  const std::uint32_t t1 = static_cast<std::uint32_t>(counter >> 32);
  for (int i = 0; i < kB; ++i) {
    std::uint32_t c0 = static_cast<std::uint32_t>(ids[i]);
    std::uint32_t c1 = static_cast<std::uint32_t>(ids[i] >> 32);
    std::uint32_t c2 = t0, c3 = t1;
    philox_lane(k0, k1, c0, c1, c2, c3);
    words[0][i] = c0;
    words[1][i] = c1;
    words[2][i] = c2;
    words[3][i] = c3;
  }
}

// Box-Muller on the four words exactly as counter_normals3: radii from words 0 and 2 (uniform
// in (0, 1]), angles from words 1 and 3 (uniform in [0, 1)); the fourth normal is discarded.
void counter_normals3_batch(std::uint64_t seed, const std::uint64_t* __restrict ids,
                            std::uint64_t counter, double* __restrict n0, double* __restrict n1,
                            double* __restrict n2) {
  const std::uint32_t k0 = static_cast<std::uint32_t>(seed);
  const std::uint32_t k1 = static_cast<std::uint32_t>(seed >> 32);
  const std::uint32_t t0 = static_cast<std::uint32_t>(counter);
  const std::uint32_t t1 = static_cast<std::uint32_t>(counter >> 32);
  constexpr double k2m32 = 1.0 / 4294967296.0;
  for (int i = 0; i < kB; ++i) {
    std::uint32_t c0 = static_cast<std::uint32_t>(ids[i]);
    std::uint32_t c1 = static_cast<std::uint32_t>(ids[i] >> 32);
    std::uint32_t c2 = t0, c3 = t1;
    philox_lane(k0, k1, c0, c1, c2, c3);
    const double u0 = (static_cast<double>(c0) + 1.0) * k2m32;
    const double u1 = (static_cast<double>(c2) + 1.0) * k2m32;
    const double r0 = std::sqrt(-2.0 * log_unit_inline(u0));
    const double r1 = std::sqrt(-2.0 * log_unit_inline(u1));
    double s0, cs0, s1, cs1;
    sincos_turns_inline(static_cast<double>(c1) * k2m32, s0, cs0);
    sincos_turns_inline(static_cast<double>(c3) * k2m32, s1, cs1);
    n0[i] = r0 * cs0;
    n1[i] = r0 * s0;
    n2[i] = r1 * cs1;
  }
}

}  // namespace rwmi
