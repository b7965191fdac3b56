#pragma once
// A sum of doubles whose value does not depend on the order of its terms: each term is cut into
// two fixed-point parts, at 2^-32 and 2^-72, that add as integers (associative, so any thread
// chunking and any split over ranks gives the same bits). Used for the hydrodynamic force and
// torque on each body (the momentum exchange over its links, paper §2.4.3), so that a body moves
// the same on any number of threads and ranks (docs/distributed.md).
//   range       |sum| < 2^31 and |term| < 2^31 (lattice units: far beyond a body's momentum
//               exchange, ~1 per link, ~10^3 for the torque of a 1000-node arm)
//   resolution  each term truncated towards zero below 2^-72 ~ 2e-22 (relative to a link's
//               term ~1e-3 this is 1e-19, below double rounding)
// A term out of range (or NaN) makes the sum NaN.
#include <cstdint>

namespace rwmi {

struct ExactSum {
  std::int64_t hi = 0;         // units of 2^-32
  std::int64_t lo = 0;         // units of 2^-72
  std::int64_t unbounded = 0;  // terms out of range (or NaN) added

  void add(double x) {
    const double scaled = x * 0x1p32;
    if (!(scaled < 0x1p63 && scaled > -0x1p63)) {  // |x| < 2^31 (and not NaN)
      ++unbounded;
      return;
    }
    const auto whole = static_cast<std::int64_t>(scaled);  // truncated towards zero
    hi += whole;
    // scaled - whole is exact (|.| < 1); its first 40 bits, truncated.
    lo += static_cast<std::int64_t>((scaled - static_cast<double>(whole)) * 0x1p40);
  }
  void add(const ExactSum& other) {
    hi += other.hi;
    lo += other.lo;
    unbounded += other.unbounded;
  }
  // The sum, rounded once to the nearest double.
  double value() const;
  // As integers (hi, lo, unbounded), for an exact sum over ranks (Communicator::sum).
  static constexpr int kWords = 3;
  void write_words(std::int64_t* words) const {
    words[0] = hi;
    words[1] = lo;
    words[2] = unbounded;
  }
  void read_words(const std::int64_t* words) {
    hi = words[0];
    lo = words[1];
    unbounded = words[2];
  }
};

}  // namespace rwmi
