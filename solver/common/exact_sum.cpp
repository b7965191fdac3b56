#include "solver/common/exact_sum.hpp"

#include <limits>

namespace rwmi {

double ExactSum::value() const {
  if (unbounded > 0) return std::numeric_limits<double>::quiet_NaN();
  // lo's whole units of 2^-32 carried into hi (floor division), so that 0 <= rest < 2^40: both
  // parts are exact doubles, their sum rounds once, and the scaling by 2^-32 is exact.
  constexpr std::int64_t unit = std::int64_t{1} << 40;
  std::int64_t carry = lo / unit;
  if (lo - carry * unit < 0) --carry;
  const std::int64_t rest = lo - carry * unit;
  return (static_cast<double>(hi + carry) + static_cast<double>(rest) * 0x1p-40) * 0x1p-32;
}

}  // namespace rwmi
