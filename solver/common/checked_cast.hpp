#pragma once
// Float-to-integer conversions that are defined for every input. static_cast<int>(x) is
// undefined behaviour for NaN, infinities and values beyond the integer's range; these check
// before they convert.
#include <cstdint>

namespace rwmi {

// The cell index of a coordinate already in cell units (x / dx), clamped to [0, n - 1]:
// floor(v) for 0 <= v < n, 0 for v < 0 and for NaN, n - 1 for v >= n and for +inf.
inline int clamped_cell(double v, int n) {
  if (!(v >= 0.0)) return 0;  // also NaN
  if (v >= static_cast<double>(n)) return n - 1;
  return static_cast<int>(v);  // 0 <= v < n: truncation is floor
}

// The same for 64-bit indices.
inline std::int64_t clamped_cell64(double v, std::int64_t n) {
  if (!(v >= 0.0)) return 0;
  if (v >= static_cast<double>(n)) return n - 1;
  return static_cast<std::int64_t>(v);
}

// True when v is finite and lies in [lo, hi]; then static_cast<T>(v) is defined.
inline bool fits_in(double v, double lo, double hi) {
  return v >= lo && v <= hi;
}

}  // namespace rwmi
