#pragma once
// LatticeSolver<T> members: storage set-up, node geometry, population access, moments and the
// time step. Included by lattice_solver_{float,double}.cpp only.
#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>

#include "solver/common/error.hpp"
#include "solver/lbm/lattice_solver.hpp"

namespace rwmi::lbm {

template <class T>
LatticeSolver<T>::LatticeSolver(const LbmConfig& config)
    : LbmSolver(config), n_(config.cells), stride_(padded_stride<T>(nodes_)) {
  params_ = make_collision_params<T>(config);
  a_.resize(static_cast<std::size_t>(kQ * stride_));
  if (config.streaming == Streaming::kReference) b_.resize(a_.size());
  initialise_populations();
  rebuild_links();
}

// Equilibrium at rho0 and the initial velocity, first touched with the kernels' row partition
// (so that the pages end up where the kernels use them).
template <class T>
void LatticeSolver<T>::initialise_populations() {
  const auto& units = config_.units;
  const Vec3 u0 = Vec3(units.velocity_to_lattice(config_.initial_velocity.x()),
                       units.velocity_to_lattice(config_.initial_velocity.y()),
                       units.velocity_to_lattice(config_.initial_velocity.z()));
  T h[kQ];
  for (int i = 0; i < kQ; ++i) h[i] = equilibrium_shifted<T>(i, 1.0, u0.x(), u0.y(), u0.z());
  const index_t rows = static_cast<index_t>(n_[1]) * n_[2], nx = n_[0];
  detail::chunks(rows, nodes_ < detail::kSerialNodes, [&](index_t r0, index_t r1) {
    const index_t begin = r0 * nx, end = r1 == rows ? stride_ : r1 * nx;  // pads: last chunk
    for (int i = 0; i < kQ; ++i) {
      std::fill(a_.begin() + i * stride_ + begin, a_.begin() + i * stride_ + end, h[i]);
      if (!b_.empty())
        std::fill(b_.begin() + i * stride_ + begin, b_.begin() + i * stride_ + end, T(0));
    }
  });
}

template <class T>
void LatticeSolver<T>::coordinates(index_t n, int (&c)[3]) const {
  if (nodes_ < (index_t{1} << 32)) {  // a 32-bit division is several times faster
    const auto m = static_cast<std::uint32_t>(n), nx = static_cast<std::uint32_t>(n_[0]),
               ny = static_cast<std::uint32_t>(n_[1]);
    const std::uint32_t row = m / nx;
    c[0] = static_cast<int>(m - row * nx);
    c[1] = static_cast<int>(row % ny);
    c[2] = static_cast<int>(row / ny);
    return;
  }
  const index_t nx = n_[0], ny = n_[1];
  c[0] = static_cast<int>(n % nx);
  c[1] = static_cast<int>((n / nx) % ny);
  c[2] = static_cast<int>(n / (nx * ny));
}

template <class T>
index_t LatticeSolver<T>::neighbour(index_t n, int dx, int dy, int dz) const {
  using detail::wrap;
  const index_t nx = n_[0], ny = n_[1];
  int c[3];
  coordinates(n, c);
  return wrap(c[0] + dx, n_[0]) + nx * (wrap(c[1] + dy, n_[1]) + ny * wrap(c[2] + dz, n_[2]));
}

template <class T>
bool LatticeSolver<T>::crosses_wall(index_t n, int dir) const {
  int c[3];
  coordinates(n, c);
  for (int a = 0; a < 3; ++a) {
    const int t = c[a] + kE[dir][a];
    if (beyond_linked_face(a, t)) return true;
  }
  return false;
}

// ---------------------------------------------------------------- population access

// Where f_i(n), the input of the next collision, is stored: a[i][n], or after an odd AA step
// count a[opp i][n - e_i].
template <class T>
index_t LatticeSolver<T>::population_slot(int i, index_t n) const {
  const bool swapped = config_.streaming == Streaming::kFast && (steps_ & 1);
  return swapped ? kOpp[i] * stride_ + neighbour(n, -kE[i][0], -kE[i][1], -kE[i][2])
                 : i * stride_ + n;
}

template <class T>
double LatticeSolver<T>::population(int i, index_t n) const {
  return static_cast<double>(a_[population_slot(i, n)]) + kW[i];
}

template <class T>
void LatticeSolver<T>::set_population(int i, index_t n, double f) {
  a_[population_slot(i, n)] = static_cast<T>(f - kW[i]);
  state_changed();
}

template <class T>
void LatticeSolver<T>::row_slots(index_t row, index_t (&base)[kQ], int (&shift)[kQ]) const {
  using detail::wrap;
  const bool swapped = config_.streaming == Streaming::kFast && (steps_ & 1);
  const int nx = n_[0], ny = n_[1], nz = n_[2];
  const int y = static_cast<int>(row % ny), z = static_cast<int>(row / ny);
  for (int i = 0; i < kQ; ++i) {
    shift[i] = swapped ? kE[i][0] : 0;
    base[i] = swapped ? kOpp[i] * stride_ + nx * (wrap(y - kE[i][1], ny) +
                                                  static_cast<index_t>(ny) * wrap(z - kE[i][2], nz))
                      : i * stride_ + row * nx;
  }
}

// Row by row through row_slots(): the same sums in the same order as through population(), so
// the same moments bit for bit.
template <class T>
void LatticeSolver<T>::compute_moments(std::vector<double>& rho,
                                       std::array<std::vector<double>, 3>& u) const {
  using detail::wrap;
  rho.resize(nodes_);
  for (auto& c : u) c.resize(nodes_);
  const int nx = n_[0];
  for_each_cell(static_cast<index_t>(n_[1]) * n_[2], [&](index_t row) {
    index_t base[kQ];
    int shift[kQ];
    row_slots(row, base, shift);
    for (int x = 0; x < nx; ++x) {
      const index_t n = row * nx + x;
      if (solid_[n]) {
        rho[n] = 1.0;
        u[0][n] = u[1][n] = u[2][n] = 0.0;
        continue;
      }
      double r = 0, j[3] = {0, 0, 0};
      for (int i = 0; i < kQ; ++i) {
        const double f = static_cast<double>(a_[base[i] + wrap(x - shift[i], nx)]) + kW[i];
        r += f;
        for (int a = 0; a < 3; ++a) j[a] += kE[i][a] * f;
      }
      rho[n] = r;
      for (int a = 0; a < 3; ++a) u[a][n] = (j[a] + 0.5 * force_lb_[a]) / r;
    }
  });
}

// Each node's deviation from the rest density is the sum of its stored populations (f_i - w_i;
// the weights sum to 1), in a fixed order; the nodes' deviations add exactly (ExactSum), so the
// mass is the same bits for any thread count and any split of the lattice over ranks.
template <class T>
FluidMass LatticeSolver<T>::mass_where_unowned(const std::vector<std::int32_t>& owner) const {
  using detail::wrap;
  const int nx = n_[0];
  std::mutex lock;
  FluidMass total;
  for_each_chunk(
      static_cast<index_t>(n_[1]) * n_[2],
      [&](index_t r0, index_t r1) {
        FluidMass part;
        for (index_t row = r0; row < r1; ++row) {
          index_t base[kQ];
          int shift[kQ];
          row_slots(row, base, shift);
          for (int x = 0; x < nx; ++x) {
            if (owner[row * nx + x] >= 0) continue;
            double deviation = 0.0;
            for (int i = 0; i < kQ; ++i)
              deviation += static_cast<double>(a_[base[i] + wrap(x - shift[i], nx)]);
            part.deviation.add(deviation);
            ++part.nodes;
          }
        }
        const std::lock_guard<std::mutex> hold(lock);
        total.add(part);
      },
      1);
  return total;
}

template <class T>
void LatticeSolver<T>::set_equilibria(const std::vector<index_t>& nodes,
                                      const std::vector<Vec3>& u) {
  const index_t count = static_cast<index_t>(nodes.size());
  detail::chunks(count, count < detail::kSerialLinks, [&](index_t k0, index_t k1) {
    for (index_t k = k0; k < k1; ++k) {
      // The stored populations carry the pre-collision momentum rho u - F/2 (Guo).
      Vec3 v;
      for (int a = 0; a < 3; ++a) v[a] = u[k][a] - 0.5 * force_lb_[a];
      for (int i = 0; i < kQ; ++i)
        a_[population_slot(i, nodes[k])] = equilibrium_shifted<T>(i, 1.0, v.x(), v.y(), v.z());
    }
  });
  state_changed();
}

// Post-collision population f_j^*(y) (shifted) right after the kernel of the given view has
// run. The incoming f_i(x) lives at a[opp i][x - e_i] after an AA even kernel, else at a[i][x].
template <class T>
T LatticeSolver<T>::post_collision(View v, int j, index_t y) const {
  switch (v) {
    case View::kAaEven:
      return a_[kOpp[j] * stride_ + y];
    case View::kAaOdd:
      return a_[j * stride_ + neighbour(y, kE[j][0], kE[j][1], kE[j][2])];
    default:
      return b_[j * stride_ + y];
  }
}

// ---------------------------------------------------------------- time step

template <class T>
void LatticeSolver<T>::step() {
  // A block of a distributed run: before each AA pair of steps (and every second step of the
  // reference scheme) the populations are in natural order, f_i(x) in a[i][x]; the two halo
  // layers get the neighbours' nodes then, and the pair updates every interior node exactly
  // (the halo's own values go stale from the outside in: one layer per step).
  const SoaField populations{a_.data(), stride_, kQ, static_cast<int>(sizeof(T))};
  const bool exchanged = exchange_.exchange && (exchange_.every_step || (steps_ & 1) == 0);
  const bool overlapped = exchanged && overlaps_exchange();
  const bool after_even = (steps_ & 1) == 1 && config_.streaming == Streaming::kFast;
  if (exchanged && !overlapped && after_even) exchange_after_even(populations);
  if (exchanged && !overlapped && !after_even) exchange_.exchange(populations);
  const VelocityOut vel = velocity_wanted() ? velocity_output() : VelocityOut{};
  int bad;
  if (overlapped) {
    bad = run_aa_even_overlapped(vel, populations);
    apply_links(View::kAaEven);
  } else if (config_.streaming == Streaming::kReference) {
    bad = run_reference(vel);
    apply_links(View::kReference);
  } else if ((steps_ & 1) == 0) {
    bad = run_aa_even(vel);
    apply_links(View::kAaEven);
  } else {
    bad = run_aa_odd(vel);
    apply_links(View::kAaOdd);
  }
  if (vel[0]) velocity_written();
  ++steps_;
  state_changed();
  if (bad) raise_guard(bad_cell_);
}

// After an even AA step the populations are node-local (f_i^*(x) in a[opp i][x]) but for the
// streams that leave the block across a face: they are stored on the block's torus, in the
// outermost layer at the opposite side, the slots a[d][x] with e_d pointing into the block there.
// A wall face's links store their incoming values in those slots (the stream of a node next to
// the wall, wrapped); they belong to this rank and must survive the exchange. What the
// neighbour would send for them is the halo node's stream out of the extended block, which no
// node reads.
template <class T>
void LatticeSolver<T>::exchange_after_even(const SoaField& populations) {
  const std::vector<index_t>& slots = wrapped_slots();
  wrapped_values_.resize(slots.size());
  for (std::size_t k = 0; k < slots.size(); ++k) wrapped_values_[k] = a_[slots[k]];
  exchange_.exchange(populations);
  for (std::size_t k = 0; k < slots.size(); ++k) a_[slots[k]] = wrapped_values_[k];
}

template <class T>
const std::vector<index_t>& LatticeSolver<T>::wrapped_slots() {
  if (!wrapped_slots_.empty()) return wrapped_slots_;
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      if ((side == 0 ? exchange_.halo_lo[a] : exchange_.halo_hi[a]) == 0) continue;
      const int layer = side == 0 ? 0 : n_[a] - 1, inward = side == 0 ? 1 : -1;
      for (index_t n = 0; n < nodes_; ++n) {
        int c[3];
        coordinates(n, c);
        if (c[a] != layer) continue;
        for (int d = 1; d < kQ; ++d)
          if (kE[d][a] == inward) wrapped_slots_.push_back(d * stride_ + n);
      }
    }
  return wrapped_slots_;
}

// The even step with the halo exchange in flight: the interior rows, then (the halo filled)
// the halo rows; the guard's first failing cell is the earlier pass's.
template <class T>
int LatticeSolver<T>::run_aa_even_overlapped(const VelocityOut& vel, const SoaField& populations) {
  if (interior_batches_.empty() && halo_runs_.empty()) split_rows_for_overlap();
  exchange_.start(populations);
  // The interior in batches, the messages driven on between them (MPI moves a large message
  // only inside its calls, unless it has a progress thread).
  int bad = 0;
  index_t cell = -1;
  for (const RowRuns& batch : interior_batches_) {
    const int b = run_aa_even(vel, &batch);
    if (b && !bad) cell = bad_cell_;
    bad += b;
    if (exchange_.progress) exchange_.progress();
  }
  exchange_.finish(populations);
  const int bad_halo = run_aa_even(vel, &halo_runs_);
  if (bad) bad_cell_ = cell;
  return bad + bad_halo;
}

template <class T>
bool LatticeSolver<T>::overlaps_exchange() const {
  return exchange_.start && exchange_.finish && !exchange_.every_step &&
         config_.streaming == Streaming::kFast && !has_solid_ && exchange_.halo_lo[0] == 0 &&
         exchange_.halo_hi[0] == 0;
}

// Rows (j + N_y k) of interior nodes and of halo nodes, as runs of at most kRun rows (so that
// a thread's share of a large run stays balanced).
template <class T>
void LatticeSolver<T>::split_rows_for_overlap() {
  constexpr index_t kRun = 8;
  const int ny = n_[1], nz = n_[2];
  const auto& lo = exchange_.halo_lo;
  const auto& hi = exchange_.halo_hi;
  auto halo_row = [&](int j, int k) {
    return j < lo[1] || j >= ny - hi[1] || k < lo[2] || k >= nz - hi[2];
  };
  RowRuns interior;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      RowRuns& runs = halo_row(j, k) ? halo_runs_ : interior;
      const index_t r = j + static_cast<index_t>(ny) * k;
      if (!runs.empty() && runs.back().second == r && runs.back().second - runs.back().first < kRun)
        ++runs.back().second;
      else
        runs.push_back({r, r + 1});
    }
  constexpr std::size_t kBatches = 16;
  const std::size_t per = (interior.size() + kBatches - 1) / kBatches;
  for (std::size_t i = 0; i < interior.size(); i += per)
    interior_batches_.emplace_back(
        interior.begin() + static_cast<std::ptrdiff_t>(i),
        interior.begin() + static_cast<std::ptrdiff_t>(std::min(i + per, interior.size())));
}

// Names the failing cell (found inside the kernel) and what is wrong there now.
template <class T>
void LatticeSolver<T>::raise_guard(index_t cell) {
  double rho = 0;
  Vec3 u = Vec3::Zero();
  moments(cell, rho, u);
  // Global indices in a block of a distributed run (node_offset).
  const std::array<int, 3>& o = config_.node_offset;
  const int i = o[0] + static_cast<int>(cell % n_[0]),
            j = o[1] + static_cast<int>((cell / n_[0]) % n_[1]),
            k = o[2] + static_cast<int>(cell / (static_cast<index_t>(n_[0]) * n_[1]));
  const double h = config_.units.dx;
  const std::string where = "cell (" + std::to_string(i) + ", " + std::to_string(j) + ", " +
                            std::to_string(k) + ") at (" + format_number((i + 0.5) * h) + ", " +
                            format_number((j + 0.5) * h) + ", " + format_number((k + 0.5) * h) +
                            ") m from the domain minimum";
  const double mach = u.norm() / std::sqrt(kCs2);
  const std::string what = !std::isfinite(rho) || !u.allFinite()
                               ? "NaN in the fluid state"
                               : "non-positive density or Mach above numerics.mach_limit = " +
                                     format_number(config_.mach_limit) +
                                     " (after the step: density " + format_number(rho) + ", Mach " +
                                     format_number(mach) + ")";
  throw NumericalError(steps_, "lbm " + where, what,
                       "reduce numerics.dt (lower Mach), use numerics.collision = "
                       "\"regularized\", add numerics.smagorinsky, or refine numerics.dx");
}

}  // namespace rwmi::lbm
