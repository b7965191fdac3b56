#pragma once
// Counter-based random numbers (Random123's Philox4x32-10). A draw is a pure function of
// (seed, stream id, counter) -- for solute particles (seed, particle id, step) -- so results
// do not depend on the thread count or on the order in which particles are processed.
#include <Random123/philox.h>
#include <Random123/uniform.hpp>

#include <array>
#include <cmath>
#include <cstdint>

namespace rwmi {

using Philox = r123::Philox4x32;

// Four independent 32-bit words for (seed, id, counter).
inline std::array<std::uint32_t, 4> philox_words(std::uint64_t seed, std::uint64_t id,
                                                 std::uint64_t counter) {
  const Philox::key_type key = {
      {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}};
  const Philox::ctr_type ctr = {
      {static_cast<std::uint32_t>(id), static_cast<std::uint32_t>(id >> 32),
       static_cast<std::uint32_t>(counter), static_cast<std::uint32_t>(counter >> 32)}};
  const Philox::ctr_type out = Philox()(ctr, key);
  return {out[0], out[1], out[2], out[3]};
}

// Uniform double in (0, 1] from a 32-bit word (never 0, so log() is safe).
inline double unit_open_closed(std::uint32_t word) {
  return (static_cast<double>(word) + 1.0) * (1.0 / 4294967296.0);
}

// Uniform double in [0, 1).
inline double unit_closed_open(std::uint32_t word) {
  return static_cast<double>(word) * (1.0 / 4294967296.0);
}

// Three standard normal deviates for (seed, id, counter) by the Box-Muller transform on the
// four Philox words (the fourth normal is discarded). This is the readable reference that any
// vectorised batch generator must reproduce.
inline std::array<double, 3> counter_normals3(std::uint64_t seed, std::uint64_t id,
                                              std::uint64_t counter) {
  constexpr double kTwoPi = 6.283185307179586;
  const auto w = philox_words(seed, id, counter);
  const double r0 = std::sqrt(-2.0 * std::log(unit_open_closed(w[0])));
  const double r1 = std::sqrt(-2.0 * std::log(unit_open_closed(w[2])));
  const double a0 = kTwoPi * unit_closed_open(w[1]);
  const double a1 = kTwoPi * unit_closed_open(w[3]);
  return {r0 * std::cos(a0), r0 * std::sin(a0), r1 * std::cos(a1)};
}

}  // namespace rwmi
