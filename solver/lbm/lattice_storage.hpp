#pragma once
// Storage helpers of the lattice solver: 64-byte aligned, uninitialised-on-resize arrays, the
// padded population block stride, index wrap on the periodic torus and the serial-or-parallel
// chunk loop with the thresholds below which a parallel region does not pay off.
#include <cstddef>
#include <new>
#include <utility>
#include <vector>

#include "solver/common/huge_pages.hpp"
#include "solver/common/parallel.hpp"

namespace rwmi::lbm {

// 64-byte aligned storage whose elements are left uninitialised on resize (so that the first
// write, the parallel initialisation, places the pages); arrays of 2 MiB and more on huge pages
// (huge_pages.hpp: the links' scattered accesses then rarely miss the TLB).
template <class T>
struct LineAllocator {
  using value_type = T;
  LineAllocator() = default;
  template <class U>
  LineAllocator(const LineAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(allocate_large(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { release_large(p, n * sizeof(T)); }
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const LineAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const LineAllocator<U>&) const noexcept {
    return false;
  }
};

template <class T>
using LineVector = std::vector<T, LineAllocator<T>>;

// Block stride: a whole number of 4 KiB pages plus five 64-byte lines, so that block q starts
// at q * 320 bytes modulo 4 KiB: the 19 blocks start on distinct L1 sets (for 128-node float
// rows their +-1 row shifts too), and every block is line-aligned.
template <class T>
index_t padded_stride(index_t nodes) {
  constexpr index_t page = 4096 / sizeof(T), pad = 320 / sizeof(T);
  return (nodes + page - 1) / page * page + pad;
}

namespace detail {

inline int wrap(int i, int n) {
  return i < 0 ? i + n : (i >= n ? i - n : i);
}

// Below these sizes a step is too short for a parallel region to pay off (on a loaded
// machine its barrier costs more than the work), so the loops run on the calling thread.
constexpr index_t kSerialNodes = index_t{1} << 15;
constexpr index_t kSerialLinks = 8192;

// for_each_chunk over [0, n), or one serial chunk when the work is small.
template <class Body>
void chunks(index_t n, bool small, Body&& body) {
  if (small) {
    if (n > 0) body(index_t{0}, n);
  } else {
    for_each_chunk(n, body, 1);
  }
}

}  // namespace detail
}  // namespace rwmi::lbm
