#pragma once
// LatticeSolver<T> members: the collision-streaming kernels -- the AA pattern's even and odd
// phases (one vectorised row kernel for both) with the solid-node fix-up, and the two-lattice
// reference -- each compiled per collision operator, Smagorinsky on/off and velocity output
// on/off. Included by lattice_solver_{float,double}.cpp only.
#include <immintrin.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "solver/lbm/lattice_solver.hpp"

namespace rwmi::lbm {
namespace detail {

// Shared bookkeeping of the guard: count of failing nodes and one failing cell.
struct GuardTally {
  std::atomic<long> bad{0};
  std::atomic<index_t> cell{-1};
  void report(long count, index_t first_cell) {
    if (count == 0) return;
    bad += count;
    index_t expected = -1;
    cell.compare_exchange_strong(expected, first_cell);
  }
  int result() const { return static_cast<int>(std::min<long>(bad, 1 << 30)); }
};

// Guard result of a run of nodes: how many failed, and the first failing x (end if none).
struct RowGuard {
  int bad = 0;
  int first_x = 0;
};

// Collision for the reference kernel: a solid node keeps its populations, reports zero
// velocity and never fails the guard (the AA kernels handle solid nodes around the kernel,
// see fix_solids).
template <class T, Collision kOp, bool kSmag, bool kMask>
[[gnu::always_inline]] inline int collide_masked(T (&h)[kQ], const CollisionParams<T>& p,
                                                 bool solid, T (&u)[3]) {
  if constexpr (kMask) {
    T keep[kQ];
#pragma GCC unroll 19
    for (int q = 0; q < kQ; ++q) keep[q] = h[q];
    const int bad = collide_node<kOp, kSmag>(h, p, u);
#pragma GCC unroll 19
    for (int q = 0; q < kQ; ++q) h[q] = solid ? keep[q] : h[q];
    for (int a = 0; a < 3; ++a) u[a] = solid ? T(0) : u[a];
    return bad & !solid;
  } else {
    (void)solid;
    return collide_node<kOp, kSmag>(h, p, u);
  }
}

// The one AA kernel, for both phases: node x of a row loads h_q from p[q][x], collides, and
// stores h_q^* to p[opp q][x] (and, with kVelocity, its velocity to vel[a][x]).
//   even step: p[q] = a[q] + row, so h_q^* goes to a[opp q][x];
//   odd step:  p[q] = a[opp q] + row(y - e_q) - e_q.x, so h_q comes from a[opp q][x - e_q] and
//              h_q^* goes to p[opp q][x] = a[q][x + e_q].
// In both phases a node reads and writes the same 19 slots and no two nodes share a slot, so
// the x iterations are independent (ivdep: the 19 row pointers alias one array). No solid
// mask here: a per-node blend keeps GCC from vectorising the loop (fix_solids instead).
template <class T, Collision kOp, bool kSmag, bool kVelocity>
[[gnu::always_inline]] inline RowGuard collide_row(T* const (&p)[kQ], float* const (&vel)[3],
                                                   int x0, int x1,
                                                   const CollisionParams<T>& params) {
  int bad = 0, first = x1;
#pragma GCC ivdep
  for (int x = x0; x < x1; ++x) {
    T h[kQ], u[3];
#pragma GCC unroll 19
    for (int q = 0; q < kQ; ++q) h[q] = p[q][x];
    const int b = collide_node<kOp, kSmag>(h, params, u);
    bad += b;
    first = std::min(first, b ? x : x1);
#pragma GCC unroll 19
    for (int q = 0; q < kQ; ++q) p[kOpp[q]][x] = h[q];
    if constexpr (kVelocity)
      for (int a = 0; a < 3; ++a) vel[a][x] = static_cast<float>(u[a]);
  }
  return {bad, first};
}

// Copies n floats to dst with non-temporal stores where dst is line-aligned: the velocity
// field is written once per step and read by the next stage, so streaming it past the caches
// saves the read-for-ownership of every line (12 of the 24 bytes per node it would cost).
inline void stream_floats(float* dst, const float* src, int n) {
  int i = 0;
#if defined(__AVX512F__)
  for (; i < n && (reinterpret_cast<std::uintptr_t>(dst + i) & 63) != 0; ++i) dst[i] = src[i];
  for (; i + 16 <= n; i += 16) _mm512_stream_ps(dst + i, _mm512_loadu_ps(src + i));
#elif defined(__AVX__)
  for (; i < n && (reinterpret_cast<std::uintptr_t>(dst + i) & 31) != 0; ++i) dst[i] = src[i];
  for (; i + 8 <= n; i += 8) _mm256_stream_ps(dst + i, _mm256_loadu_ps(src + i));
#endif
  for (; i < n; ++i) dst[i] = src[i];
}

// Rows [r0, r1) of an AA phase; row_pointers(r, p) sets the 19 pointers of row r. Only the
// odd phase wraps in x: its two row end nodes use pointers shifted so that the interior's
// x - e_q becomes wrap(x - e_q) (and x + e_q of the stores wrap(x + e_q)).
template <bool kOdd, class T, Collision kOp, bool kSmag, bool kVelocity, class RowPointers>
void collide_aa_rows(index_t r0, index_t r1, int nx, const CollisionParams<T>& params,
                     RowPointers& row_pointers, const std::array<float*, 3>& vel,
                     GuardTally& tally) {
  long bad = 0;
  index_t first = -1;
  // With kVelocity the kernel writes the row's velocity to this buffer (in L1), streamed out
  // after the row.
  std::vector<float> row_velocity(kVelocity ? 3 * static_cast<std::size_t>(nx) : 0);
  for (index_t r = r0; r < r1; ++r) {
    T* p[kQ];
    row_pointers(r, p);
    float* v[3] = {nullptr, nullptr, nullptr};
    if constexpr (kVelocity)
      for (int a = 0; a < 3; ++a) v[a] = row_velocity.data() + a * nx;
    auto tally_row = [&](RowGuard g) {
      if (g.bad && first < 0) first = r * nx + g.first_x;
      bad += g.bad;
    };
    if constexpr (!kOdd) {
      tally_row(collide_row<T, kOp, kSmag, kVelocity>(p, v, 0, nx, params));
    } else {
      // Interior without x wrap, then the two ends with x - e_q wrapped.
      tally_row(collide_row<T, kOp, kSmag, kVelocity>(p, v, 1, nx - 1, params));
      for (int x = 0; x < nx; x += std::max(nx - 1, 1)) {  // x = 0 and nx - 1 if distinct
        T* e[kQ];
        for (int q = 0; q < kQ; ++q) e[q] = p[q] + (wrap(x - kE[q][0], nx) + kE[q][0] - x);
        tally_row(collide_row<T, kOp, kSmag, kVelocity>(e, v, x, x + 1, params));
      }
    }
    if constexpr (kVelocity)
      for (int a = 0; a < 3; ++a) stream_floats(vel[a] + r * nx, v[a], nx);
  }
  if constexpr (kVelocity) _mm_sfence();  // the streamed stores before the kernel returns
  tally.report(bad, first);
}

}  // namespace detail

// Calls kernel(op, smagorinsky, mask, velocity) with std::integral_constant tags for the
// run-time configuration (mask: collide only fluid nodes; velocity: write the node velocity),
// so that each combination is a separately compiled kernel.
template <class T>
template <class Kernel>
void LatticeSolver<T>::dispatch(bool mask, bool velocity, Kernel&& kernel) {
  const bool smag = config_.smagorinsky > 0;
  auto by_velocity = [&](auto op, auto sm, auto mk) {
    if (velocity)
      kernel(op, sm, mk, std::true_type{});
    else
      kernel(op, sm, mk, std::false_type{});
  };
  auto by_mask = [&](auto op, auto sm) {
    if (mask)
      by_velocity(op, sm, std::true_type{});
    else
      by_velocity(op, sm, std::false_type{});
  };
  auto by_smag = [&](auto op) {
    if (smag)
      by_mask(op, std::true_type{});
    else
      by_mask(op, std::false_type{});
  };
  switch (config_.collision) {
    case Collision::kBgk:
      by_smag(std::integral_constant<Collision, Collision::kBgk>{});
      break;
    case Collision::kTrt:
      by_smag(std::integral_constant<Collision, Collision::kTrt>{});
      break;
    default:
      by_smag(std::integral_constant<Collision, Collision::kRegularized>{});
  }
}

template <class T>
int LatticeSolver<T>::run_aa_even(const VelocityOut& vel, const RowRuns* runs) {
  return run_aa<false>(
      [&](index_t r, T*(&p)[kQ]) {
        for (int q = 0; q < kQ; ++q) p[q] = a_.data() + q * stride_ + r * n_[0];
      },
      vel, runs);
}

template <class T>
int LatticeSolver<T>::run_aa_odd(const VelocityOut& vel) {
  using detail::wrap;
  const index_t ny = n_[1], nx = n_[0];
  return run_aa<true>(
      [&](index_t r, T*(&p)[kQ]) {
        const int j = static_cast<int>(r % ny), k = static_cast<int>(r / ny);
        for (int q = 0; q < kQ; ++q) {
          const index_t rs = wrap(j - kE[q][1], n_[1]) + ny * wrap(k - kE[q][2], n_[2]);
          p[q] = a_.data() + kOpp[q] * stride_ + rs * nx - kE[q][0];
        }
      },
      vel);
}

// Runs the AA kernel of one phase over all rows, solid nodes fixed up around it.
template <class T>
template <bool kOdd, class RowPointers>
int LatticeSolver<T>::run_aa(RowPointers&& row_pointers, const VelocityOut& vel,
                             const RowRuns* runs) {
  detail::GuardTally tally;
  const index_t rows = static_cast<index_t>(n_[1]) * n_[2];
  const int nx = n_[0];
  const CollisionParams<T> params = params_;
  // Row runs are used without solid nodes only (overlaps_exchange).
  if (!runs) fix_solids<kOdd, true>(row_pointers, vel);
  dispatch(false, vel[0] != nullptr, [&](auto op, auto sm, auto mk, auto vl) {
    constexpr Collision kOp = decltype(op)::value;
    constexpr bool kSmag = decltype(sm)::value, kVelocity = decltype(vl)::value;
    if constexpr (!decltype(mk)::value) {  // never masked (fix_solids); saves compiling it
      if (!runs) {
        detail::chunks(rows, nodes_ < detail::kSerialNodes, [&](index_t r0, index_t r1) {
          detail::collide_aa_rows<kOdd, T, kOp, kSmag, kVelocity>(r0, r1, nx, params, row_pointers,
                                                                  vel, tally);
        });
        return;
      }
      const auto count = static_cast<index_t>(runs->size());
      detail::chunks(count, nodes_ < detail::kSerialNodes, [&](index_t i0, index_t i1) {
        for (index_t i = i0; i < i1; ++i)
          detail::collide_aa_rows<kOdd, T, kOp, kSmag, kVelocity>(
              (*runs)[i].first, (*runs)[i].second, nx, params, row_pointers, vel, tally);
      });
    }
  });
  if (!runs) fix_solids<kOdd, false>(row_pointers, vel);
  bad_cell_ = tally.cell;
  return tally.result();
}

// Solid nodes in the AA kernels: instead of a masked collision (a blend per node, which GCC
// leaves scalar), the unmasked vectorised kernel runs over every node, and solid nodes are
// fixed up around it, run by run along x with the kernel's own row pointers: before the
// kernel, the 19 values a solid node reads (p[q][x]) are saved and replaced by the rest state
// (h = 0: rho = 1, u = 0, so the guard never fires there); after it, the saved values are
// written uncollided to the slots the node writes (p[opp q][x]) -- exactly what the masked
// kernel does -- and the node's velocity output (F/2 from the rest state) is set to 0. A
// node's 19 read slots are its 19 write slots and no other node's, so nothing else sees the
// placeholder.
template <class T>
template <bool kOdd, bool kPark, class RowPointers>
void LatticeSolver<T>::fix_solids(RowPointers&& row_pointers, const VelocityOut& vel) {
  using detail::wrap;
  const index_t count = static_cast<index_t>(solid_runs_.size());
  const int nx = n_[0];
  detail::chunks(count, count < detail::kSerialNodes / 64, [&](index_t s0, index_t s1) {
    for (index_t s = s0; s < s1; ++s) {
      const SolidRun& run = solid_runs_[s];
      T* p[kQ];
      row_pointers(run.row, p);
      if (kOdd && (run.x0 == 0 || run.x1 == nx))  // a one-node run at a wrapped row end
        for (int q = 0; q < kQ; ++q) p[q] += wrap(run.x0 - kE[q][0], nx) + kE[q][0] - run.x0;
      const int len = run.x1 - run.x0;
      T* saved = solid_saved_.data() + run.saved - run.x0;
      for (int q = 0; q < kQ; ++q, saved += len) {
        if constexpr (kPark) {
          T* __restrict in = p[q];
          for (int x = run.x0; x < run.x1; ++x) {
            saved[x] = in[x];
            in[x] = T(0);
          }
        } else {
          T* __restrict out = p[kOpp[q]];
          for (int x = run.x0; x < run.x1; ++x) out[x] = saved[x];
        }
      }
      if (!kPark && vel[0])
        for (int a = 0; a < 3; ++a)
          std::fill(vel[a] + run.row * nx + run.x0, vel[a] + run.row * nx + run.x1, 0.0f);
    }
  });
}

// Readable two-lattice reference: collide a -> b node by node, then pull b -> a.
template <class T>
int LatticeSolver<T>::run_reference(const VelocityOut& vel) {
  detail::GuardTally tally;
  const index_t stride = stride_;
  const CollisionParams<T> p = params_;
  dispatch(has_solid_, vel[0] != nullptr, [&](auto op, auto sm, auto mk, auto vl) {
    constexpr Collision kOp = decltype(op)::value;
    constexpr bool kSmag = decltype(sm)::value, kMask = decltype(mk)::value;
    constexpr bool kVelocity = decltype(vl)::value;
    detail::chunks(nodes_, nodes_ < detail::kSerialNodes, [&](index_t n0, index_t n1) {
      long bad = 0;
      index_t first = -1;
      for (index_t n = n0; n < n1; ++n) {
        T h[kQ], u[3];
        for (int q = 0; q < kQ; ++q) h[q] = a_[q * stride + n];
        const int b = detail::collide_masked<T, kOp, kSmag, kMask>(h, p, kMask && solid_[n], u);
        for (int q = 0; q < kQ; ++q) b_[q * stride + n] = h[q];
        if constexpr (kVelocity)
          for (int a = 0; a < 3; ++a) vel[a][n] = static_cast<float>(u[a]);
        if (b && first < 0) first = n;
        bad += b;
      }
      tally.report(bad, first);
    });
  });
  pull_stream();
  bad_cell_ = tally.cell;
  return tally.result();
}

// Pull streaming: f_q(x) = f_q^*(x - e_q), periodic on the torus (links fix the rest).
template <class T>
void LatticeSolver<T>::pull_stream() {
  using detail::wrap;
  const index_t rows = static_cast<index_t>(n_[1]) * n_[2], nx = n_[0], ny = n_[1];
  const index_t stride = stride_;
  detail::chunks(rows, nodes_ < detail::kSerialNodes, [&](index_t r0, index_t r1) {
    for (index_t r = r0; r < r1; ++r) {
      const int j = static_cast<int>(r % ny), k = static_cast<int>(r / ny);
      for (int i = 0; i < n_[0]; ++i)
        for (int q = 0; q < kQ; ++q) {
          const index_t from = wrap(i - kE[q][0], n_[0]) +
                               nx * (wrap(j - kE[q][1], n_[1]) + ny * wrap(k - kE[q][2], n_[2]));
          a_[q * stride + r * nx + i] = b_[q * stride + from];
        }
    }
  });
}

}  // namespace rwmi::lbm
