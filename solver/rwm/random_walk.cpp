#include "solver/rwm/random_walk.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>

#include "solver/common/checked_cast.hpp"
#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"
#include "solver/common/rng.hpp"
#include "solver/rwm/normal_batch.hpp"

namespace rwmi {

// ---------------------------------------------------------------------------------------------
// Domain boundaries of one axis.

namespace {

// Beyond this many domain lengths from the domain a coordinate keeps no digits that place it
// inside (a double has 53 bits, 2^50 ~ 1e15): wrapping or folding it would give noise. Such a
// coordinate becomes NaN, which the step's finiteness check reports as a blow-up (exit 3),
// never a loop of 10^16 iterations.
constexpr double kMaxPeriodsAway = 1e15;

// Wraps q into [lo, hi) for a periodic axis. Far excursions (several periods) are reduced with
// floor first; the final guards handle lo - tiny + L rounding up to hi.
void wrap_periodic(double& q, double lo, double hi) {
  const double length = hi - lo;
  if (!(std::abs(q - lo) < kMaxPeriodsAway * length)) {
    q = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  if (q < lo - 4.0 * length || q >= hi + 4.0 * length) {
    q -= length * std::floor((q - lo) / length);
  }
  for (int k = 0; k < 8 && q < lo; ++k) q += length;
  for (int k = 0; k < 8 && q >= hi; ++k) q -= length;
  if (q < lo - length || q >= hi + length || !std::isfinite(q))
    q = std::numeric_limits<double>::quiet_NaN();
  else if (q < lo)
    q = lo;
  else if (q >= hi)
    q = std::nextafter(hi, lo);
}

// Both faces reflecting: the reflections form a 2L-periodic triangle wave, used directly for
// very long steps; otherwise the image reflections are applied one at a time.
int reflect_or_leave(double& q, int axis, double lo, double hi, FaceBoundary low,
                     FaceBoundary high) {
  const double length = hi - lo;
  if (low == FaceBoundary::kReflecting && high == FaceBoundary::kReflecting &&
      !(std::abs(q - lo) < kMaxPeriodsAway * length)) {
    q = std::numeric_limits<double>::quiet_NaN();
    return -1;
  }
  if (low == FaceBoundary::kReflecting && high == FaceBoundary::kReflecting &&
      (q < lo - 4.0 * length || q > hi + 4.0 * length)) {
    double r = std::fmod(q - lo, 2.0 * length);
    if (r < 0.0) r += 2.0 * length;
    q = (r > length) ? hi - (r - length) : lo + r;
  }
  // At most a few reflections remain (far steps were folded above); a non-finite q falls
  // through both tests and is reported by the step's finiteness check.
  for (int k = 0; k < 64; ++k) {
    if (q < lo) {
      if (low == FaceBoundary::kOpen) return 2 * axis;
      q = 2.0 * lo - q;  // image reflection about the face x = lo
    } else if (q > hi) {
      if (high == FaceBoundary::kOpen) return 2 * axis + 1;
      q = 2.0 * hi - q;  // image reflection about the face x = hi
    } else {
      return -1;
    }
  }
  q = std::numeric_limits<double>::quiet_NaN();  // still outside: a step beyond any meaning
  return -1;
}

}  // namespace

int apply_axis_boundary(double& q, int axis, const SoluteDomain& domain) {
  const double lo = domain.lo[axis], hi = domain.hi[axis];
  if (q >= lo && q < hi) return -1;
  const FaceBoundary low = domain.faces[2 * axis], high = domain.faces[2 * axis + 1];
  if (low == FaceBoundary::kPeriodic) {
    wrap_periodic(q, lo, hi);
    return -1;
  }
  return reflect_or_leave(q, axis, lo, hi, low, high);
}

namespace {

// Boundaries for particle i after its move; marks it for removal when it left. Returns the face
// it left through or -1.
int apply_boundaries(SoluteParticles& p, std::size_t i, const SoluteDomain& domain) {
  double* coord[3] = {&p.x[i], &p.y[i], &p.z[i]};
  for (int axis = 0; axis < 3; ++axis) {
    const int face = apply_axis_boundary(*coord[axis], axis, domain);
    if (face >= 0) {
      p.mark_for_removal(i);
      return face;
    }
  }
  return -1;
}

// ---------------------------------------------------------------------------------------------
// The fast kernel: blocks of kNormalBatch particles, normals from the vectorised generator,
// velocities from the concrete sampler, a vectorised in-box test, and the scalar boundary code
// only for blocks with a particle outside the box.

template <class Sampler>
struct SamplerTraits {
  static constexpr bool kZero = std::is_same_v<Sampler, ZeroFlow>;
  static constexpr bool kConstant = std::is_same_v<Sampler, ConstantFlow>;
  static constexpr bool kLattice = std::is_same_v<Sampler, LatticeVelocityField> ||
                                   std::is_same_v<Sampler, LatticeVelocityFieldF>;
};

struct LeftCounts {
  std::atomic<std::uint64_t> face[6];
  // Particles whose new position is not finite, and the smallest id among them.
  std::atomic<std::uint64_t> nonfinite{0};
  std::atomic<std::uint64_t> first_nonfinite_id{~std::uint64_t{0}};
};

bool finite3(double x, double y, double z) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
}

// After the boundaries of one block: counts the particles whose position is not finite. Their
// NaN is never taken for a removal mark (SoluteParticles::is_marked tests the mark's own bit
// pattern), and finish_step stops the run before anything is removed.
void count_nonfinite(const SoluteParticles& p, index_t b, int m, LeftCounts& left) {
  std::uint64_t count = 0, first = ~std::uint64_t{0};
  for (int i = 0; i < m; ++i) {
    const auto k = static_cast<std::size_t>(b + i);
    if (SoluteParticles::is_marked(p.x[k]) || finite3(p.x[k], p.y[k], p.z[k])) continue;
    ++count;
    first = std::min(first, p.id[k]);
  }
  if (count == 0) return;
  left.nonfinite.fetch_add(count, std::memory_order_relaxed);
  std::uint64_t seen = left.first_nonfinite_id.load();
  while (first < seen && !left.first_nonfinite_id.compare_exchange_weak(seen, first)) {
  }
}

template <class Sampler>
void step_chunk(SoluteParticles& p, const Sampler& sampler, const SoluteDomain& domain,
                const RandomWalkParams& params, std::uint64_t step, index_t begin, index_t end,
                LeftCounts& left) {
  constexpr int kB = kNormalBatch;
  const double dt = params.dt;
  const double sigma = std::sqrt(2.0 * params.diffusion * params.dt);
  const double lox = domain.lo.x(), loy = domain.lo.y(), loz = domain.lo.z();
  const double hix = domain.hi.x(), hiy = domain.hi.y(), hiz = domain.hi.z();
  double* const x = p.x.data();
  double* const y = p.y.data();
  double* const z = p.z.data();
  const std::uint64_t* const ids = p.id.data();
  const bool keep_prev = p.tracks_previous();
  std::uint64_t local_left[6] = {0, 0, 0, 0, 0, 0};

  alignas(64) std::uint64_t block_ids[kB];
  alignas(64) double n0[kB], n1[kB], n2[kB];
  alignas(64) double ux[kB], uy[kB], uz[kB];
  double cx = 0.0, cy = 0.0, cz = 0.0;
  if constexpr (SamplerTraits<Sampler>::kConstant) {
    cx = sampler.u.x() * dt;
    cy = sampler.u.y() * dt;
    cz = sampler.u.z() * dt;
  }

  for (index_t b = begin; b < end; b += kB) {
    const int m = static_cast<int>(std::min<index_t>(kB, end - b));
    if (m == kB) {
      std::memcpy(block_ids, ids + b, sizeof block_ids);
    } else {
      for (int i = 0; i < kB; ++i) block_ids[i] = i < m ? ids[b + i] : 0;
    }
    counter_normals3_batch(params.seed, block_ids, step, n0, n1, n2);
    double* const bx = x + b;
    double* const by = y + b;
    double* const bz = z + b;
    if (keep_prev) {
      std::memcpy(p.x_prev.data() + b, bx, m * sizeof(double));
      std::memcpy(p.y_prev.data() + b, by, m * sizeof(double));
      std::memcpy(p.z_prev.data() + b, bz, m * sizeof(double));
    }
    int outside = 0;
    // s - s is 0 for a finite sum and NaN otherwise: one subtraction per particle.
    double finite_sum = 0.0;
    if constexpr (SamplerTraits<Sampler>::kZero || SamplerTraits<Sampler>::kConstant) {
      for (int i = 0; i < m; ++i) {
        const double qx = bx[i] + cx + sigma * n0[i];
        const double qy = by[i] + cy + sigma * n1[i];
        const double qz = bz[i] + cz + sigma * n2[i];
        bx[i] = qx;
        by[i] = qy;
        bz[i] = qz;
        finite_sum += (qx + qy + qz) - (qx + qy + qz);
        outside |= (qx < lox) | (qx >= hix) | (qy < loy) | (qy >= hiy) | (qz < loz) | (qz >= hiz);
      }
    } else {
      if constexpr (SamplerTraits<Sampler>::kLattice) {
        static_assert(Sampler::kMaxBlock >= kB);
        sampler.sample_block(bx, by, bz, m, ux, uy, uz);
      } else {
        for (int i = 0; i < m; ++i) sampler.sample(bx[i], by[i], bz[i], ux[i], uy[i], uz[i]);
      }
      for (int i = 0; i < m; ++i) {
        const double qx = bx[i] + ux[i] * dt + sigma * n0[i];
        const double qy = by[i] + uy[i] * dt + sigma * n1[i];
        const double qz = bz[i] + uz[i] * dt + sigma * n2[i];
        bx[i] = qx;
        by[i] = qy;
        bz[i] = qz;
        finite_sum += (qx + qy + qz) - (qx + qy + qz);
        outside |= (qx < lox) | (qx >= hix) | (qy < loy) | (qy >= hiy) | (qz < loz) | (qz >= hiz);
      }
    }
    if (outside) {
      for (int i = 0; i < m; ++i) {
        const int face = apply_boundaries(p, static_cast<std::size_t>(b + i), domain);
        if (face >= 0) ++local_left[face];
      }
    }
    if (outside || finite_sum != 0.0) count_nonfinite(p, b, m, left);
  }
  for (int f = 0; f < 6; ++f) {
    if (local_left[f]) left.face[f].fetch_add(local_left[f], std::memory_order_relaxed);
  }
}

void finish_step(SoluteParticles& p, const LeftCounts& left, SoluteLedger& ledger,
                 std::uint64_t step) {
  if (const std::uint64_t bad = left.nonfinite.load())
    throw NumericalError(static_cast<long>(step) + 1,  // the step being taken, from 1
                         "solute particle id " + std::to_string(left.first_nonfinite_id.load()),
                         std::to_string(bad) +
                             " solute particle position(s) became non-finite or moved too far "
                             "to place in the domain",
                         "check the flow velocity, solute.diffusion and numerics.dt (a step "
                         "should move a particle much less than the domain size)");
  std::uint64_t total = 0;
  for (int f = 0; f < 6; ++f) {
    const std::uint64_t n = left.face[f].load();
    ledger.record_left(f, n);
    total += n;
  }
  // ledger.present was decremented by record_left; it is compared with the storage size by
  // SoluteLedger::matches, not copied from it.
  if (total > 0) p.remove_marked();
}

const NodeGrid* lattice_grid(const VelocitySampler& sampler) {
  if (const auto* d = std::get_if<LatticeVelocityField>(&sampler)) return &d->grid;
  if (const auto* f = std::get_if<LatticeVelocityFieldF>(&sampler)) return &f->grid;
  return nullptr;
}

}  // namespace

void random_walk_step(SoluteParticles& particles, const VelocitySampler& sampler,
                      const SoluteDomain& domain, const RandomWalkParams& params,
                      std::uint64_t step, SoluteLedger& ledger) {
  if (const NodeGrid* grid = lattice_grid(sampler)) {
    if (params.sort_interval > 0 && step % static_cast<std::uint64_t>(params.sort_interval) == 0)
      sort_by_cell(particles, *grid);
  }
  if (particles.tracks_previous()) {
    particles.x_prev.resize(particles.size());
    particles.y_prev.resize(particles.size());
    particles.z_prev.resize(particles.size());
  }
  LeftCounts left;
  for (auto& f : left.face) f.store(0);
  std::visit(
      [&](const auto& concrete) {
        for_each_chunk(
            static_cast<index_t>(particles.size()),
            [&](index_t begin, index_t end) {
              step_chunk(particles, concrete, domain, params, step, begin, end, left);
            },
            kNormalBatch);
      },
      sampler);
  finish_step(particles, left, ledger, step);
}

void random_walk_step_reference(SoluteParticles& particles, const VelocitySampler& sampler,
                                const SoluteDomain& domain, const RandomWalkParams& params,
                                std::uint64_t step, SoluteLedger& ledger) {
  const double sigma = std::sqrt(2.0 * params.diffusion * params.dt);
  LeftCounts left;
  for (auto& f : left.face) f.store(0);
  if (particles.tracks_previous()) {
    particles.x_prev = particles.x;
    particles.y_prev = particles.y;
    particles.z_prev = particles.z;
  }
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const Vec3 u = velocity_at(sampler, particles.position(i));
    const auto zeta = counter_normals3(params.seed, particles.id[i], step);
    particles.x[i] += u.x() * params.dt + sigma * zeta[0];
    particles.y[i] += u.y() * params.dt + sigma * zeta[1];
    particles.z[i] += u.z() * params.dt + sigma * zeta[2];
    const int face = apply_boundaries(particles, i, domain);
    if (face >= 0) left.face[face].fetch_add(1);
  }
  for (std::size_t i = 0; i < particles.size(); ++i)
    count_nonfinite(particles, static_cast<index_t>(i), 1, left);
  finish_step(particles, left, ledger, step);
}

// ---------------------------------------------------------------------------------------------
// Counting sort by lattice cell (i fastest, as the node arrays), so that consecutive particles
// read neighbouring nodes and the field is swept in memory order. Grids with more than 2^22
// cells are sorted by groups of 2, 4, ... cells along x to keep the histogram small. Keys in
// parallel; histogram, prefix sum and scatter serial (stable, so the order -- and everything
// downstream -- is deterministic); the gathers in parallel.

void sort_by_cell(SoluteParticles& particles, const NodeGrid& grid) {
  const index_t n = static_cast<index_t>(particles.size());
  if (n < 2) return;
  auto& s = particles.scratch;
  const int nx = grid.n[0], ny = grid.n[1], nz = grid.n[2];
  int shift = 0;
  while ((static_cast<std::uint64_t>((nx + (1 << shift) - 1) >> shift) * ny * nz) > (1u << 22) &&
         (1 << shift) < nx)
    ++shift;
  const std::uint32_t groups_x = static_cast<std::uint32_t>((nx + (1 << shift) - 1) >> shift);
  const std::uint32_t buckets =
      groups_x * static_cast<std::uint32_t>(ny) * static_cast<std::uint32_t>(nz);
  s.keys.resize(particles.size());
  s.order.resize(particles.size());
  s.counts.assign(buckets + 1, 0);
  const double* x = particles.x.data();
  const double* y = particles.y.data();
  const double* z = particles.z.data();
  std::uint32_t* keys = s.keys.data();
  const double inv_dx = 1.0 / grid.dx, lox = grid.lo.x(), loy = grid.lo.y(), loz = grid.lo.z();
  const double fx = grid.first[0], fy = grid.first[1], fz = grid.first[2];
  for_each_index(n, [=](index_t p) {
    // On a rank's block the cell is shifted into it (NodeGrid::first; 0 on one rank).
    const int i = clamped_cell((x[p] - lox) * inv_dx - fx, nx);
    const int j = clamped_cell((y[p] - loy) * inv_dx - fy, ny);
    const int k = clamped_cell((z[p] - loz) * inv_dx - fz, nz);
    keys[p] = (static_cast<std::uint32_t>(i) >> shift) +
              groups_x * (static_cast<std::uint32_t>(j) + static_cast<std::uint32_t>(ny) * k);
  });
  std::uint32_t* counts = s.counts.data();
  for (index_t p = 0; p < n; ++p) ++counts[keys[p] + 1];
  for (std::uint32_t b = 0; b < buckets; ++b) counts[b + 1] += counts[b];
  std::uint32_t* order = s.order.data();
  for (index_t p = 0; p < n; ++p) order[counts[keys[p]]++] = static_cast<std::uint32_t>(p);
  particles.permute(s.order);
}

}  // namespace rwmi
