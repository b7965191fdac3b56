#pragma once
// Velocity samplers u(x) for the random-walk step (paper Eq. 2): zero, constant, two analytic
// fields and trilinear interpolation of a lattice velocity field (paper §2.4.1). Each sampler is
// a small value type with an inline `sample`; random_walk_step dispatches on the variant once
// per step and runs a kernel templated on the concrete sampler.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <variant>

#include "solver/common/vec.hpp"
#include "solver/rwm/node_grid.hpp"

namespace rwmi {

struct ZeroFlow {
  void sample(double, double, double, double& ux, double& uy, double& uz) const {
    ux = uy = uz = 0.0;
  }
};

struct ConstantFlow {
  Vec3 u = Vec3::Zero();  // m/s
  void sample(double, double, double, double& ux, double& uy, double& uz) const {
    ux = u.x();
    uy = u.y();
    uz = u.z();
  }
};

// Plane Poiseuille flow between two walls normal to `wall_axis` at wall_lo < wall_hi, flowing
// along `flow_axis` (!= wall_axis): u = 4 u_max s (1 - s), s = (x_wall - wall_lo) /
// (wall_hi - wall_lo); zero outside the channel.
struct PlanePoiseuille {
  int wall_axis = 1;
  int flow_axis = 0;
  double wall_lo = 0.0, wall_hi = 1.0;  // m
  double u_max = 0.0;                   // m/s, centre-line velocity
  void sample(double x, double y, double z, double& ux, double& uy, double& uz) const {
    const double p[3] = {x, y, z};
    const double s = (p[wall_axis] - wall_lo) / (wall_hi - wall_lo);
    const double u = (s > 0.0 && s < 1.0) ? 4.0 * u_max * s * (1.0 - s) : 0.0;
    double out[3] = {0.0, 0.0, 0.0};
    out[flow_axis] = u;
    ux = out[0];
    uy = out[1];
    uz = out[2];
  }
};

// Uniform (simple) shear: u along `flow_axis` = rate * (x_gradient - reference).
struct UniformShear {
  int gradient_axis = 1;
  int flow_axis = 0;
  double rate = 0.0;       // 1/s
  double reference = 0.0;  // m, where u = 0
  void sample(double x, double y, double z, double& ux, double& uy, double& uz) const {
    const double p[3] = {x, y, z};
    double out[3] = {0.0, 0.0, 0.0};
    out[flow_axis] = rate * (p[gradient_axis] - reference);
    ux = out[0];
    uy = out[1];
    uz = out[2];
  }
};

// One axis of the trilinear stencil: the two node indices and the weight f of node i1
// (weight 1 - f for i0). Nodes sit at cell centres, so g = (p - lo)/dx - 0.5 is the position in
// node units. Periodic axes wrap across the seam (last node n-1 and node 0 are neighbours);
// non-periodic axes clamp to the nearest node in the half cell between the outermost node and
// the domain face (constant extrapolation), and the last cell [n-2, n-1] interpolates normally.
struct AxisStencil {
  int i0, i1;
  double f;
};

// On a rank's block (NodeGrid::first and whole, distributed runs) the stencil is that of the
// whole grid -- the same g and weights, bit for bit -- with its node indices shifted by
// -first into the block; a periodic axis does not wrap there (the halo holds the nodes across
// the seam), and indices are clamped to the block.
inline AxisStencil block_indices(AxisStencil s, int n, int first, int whole) {
  if (whole == 0) return s;
  s.i0 = std::clamp(s.i0 - first, 0, n - 1);
  s.i1 = std::clamp(s.i1 - first, 0, n - 1);
  return s;
}

inline AxisStencil axis_stencil(double p, double lo, double dx, int n, bool periodic, int first = 0,
                                int whole = 0) {
  const int local_n = n;
  if (whole > 0) n = whole;
  const double g = (p - lo) / dx - 0.5;
  if (periodic) {
    // Clamped before the conversion (a NaN or a far point would make it undefined); points in
    // the box have -1 < g < n. A NaN gives NaN weights, which the step reports.
    const double fl = std::floor(g > -1.0 ? (g < n ? g : n) : -1.0);
    int i0 = static_cast<int>(fl);
    if (whole > 0) return block_indices({i0, i0 + 1, g - fl}, local_n, first, whole);
    if (i0 < 0 || i0 >= n) i0 = ((i0 % n) + n) % n;
    const int i1 = (i0 + 1 == n) ? 0 : i0 + 1;
    return {i0, i1, g - fl};
  }
  if (!(g > 0.0)) return block_indices({0, 0, 0.0}, local_n, first, whole);
  if (g >= n - 1) return block_indices({n - 1, n - 1, 0.0}, local_n, first, whole);
  const double fl = std::floor(g);
  const int i0 = static_cast<int>(fl);
  return block_indices({i0, i0 + 1, g - fl}, local_n, first, whole);
}

// The stencil of coordinate p on axis a of `grid`.
inline AxisStencil axis_stencil(double p, const NodeGrid& grid, int a) {
  return axis_stencil(p, grid.lo[a], grid.dx, grid.n[a], grid.periodic[a], grid.first[a],
                      grid.whole[a]);
}

// Lattice velocity field on a NodeGrid, components as SoA arrays of float or double; the
// arrays are not owned and must outlive the sampler. Values are in any unit: the interpolated
// velocity times `to_si` is m/s (the LBM hands over lattice units in float with to_si = dx/dt;
// SI arrays use 1). `sample` is the readable scalar version; `sample_block` computes the same
// interpolation for up to kMaxBlock points with branch-free loops that the compiler vectorises
// (the step kernel uses it).
template <class T>
struct LatticeVelocityFieldT {
  static constexpr int kMaxBlock = 16;
  NodeGrid grid;
  const T* ux = nullptr;
  const T* uy = nullptr;
  const T* uz = nullptr;
  double to_si = 1.0;

  void sample(double x, double y, double z, double& vx, double& vy, double& vz) const {
    const AxisStencil sx = axis_stencil(x, grid, 0);
    const AxisStencil sy = axis_stencil(y, grid, 1);
    const AxisStencil sz = axis_stencil(z, grid, 2);
    const std::ptrdiff_t nx = grid.n[0], nxy = nx * grid.n[1];
    const std::ptrdiff_t r00 = sy.i0 * nx + sz.i0 * nxy, r10 = sy.i1 * nx + sz.i0 * nxy;
    const std::ptrdiff_t r01 = sy.i0 * nx + sz.i1 * nxy, r11 = sy.i1 * nx + sz.i1 * nxy;
    const std::ptrdiff_t idx[8] = {sx.i0 + r00, sx.i1 + r00, sx.i0 + r10, sx.i1 + r10,
                                   sx.i0 + r01, sx.i1 + r01, sx.i0 + r11, sx.i1 + r11};
    const double gx = 1.0 - sx.f, gy = 1.0 - sy.f, gz = 1.0 - sz.f;
    const double w[8] = {gx * gy * gz,   sx.f * gy * gz,   gx * sy.f * gz,   sx.f * sy.f * gz,
                         gx * gy * sz.f, sx.f * gy * sz.f, gx * sy.f * sz.f, sx.f * sy.f * sz.f};
    double ax = 0.0, ay = 0.0, az = 0.0;
    for (int c = 0; c < 8; ++c) {
      ax += w[c] * static_cast<double>(ux[idx[c]]);
      ay += w[c] * static_cast<double>(uy[idx[c]]);
      az += w[c] * static_cast<double>(uz[idx[c]]);
    }
    vx = to_si * ax;
    vy = to_si * ay;
    vz = to_si * az;
  }

  // The same stencil as axis_stencil for m <= kMaxBlock coordinates of one axis, in the form
  // i1 = i0 + 1 (or the seam) with the clamped half cells expressed as f = 0 or f = 1.
  static void block_stencil(const double* q, int m, const NodeGrid& grid, int axis, int* i0,
                            int* i1, double* f) {
    const double lo = grid.lo[axis], dx = grid.dx;
    const bool periodic = grid.periodic[axis];
    const int first = grid.first[axis], whole = grid.whole[axis];
    int n = grid.n[axis];
    const int local_n = n;
    const bool block = whole > 0;  // a rank's block: the whole grid's stencil, shifted
    if (block) n = whole;
    const double inv = 1.0 / dx;
    const double top = n - 1;
    const int last_pair = n >= 2 ? n - 2 : 0;
    for (int k = 0; k < m; ++k) {
      const double g = (q[k] - lo) * inv - 0.5;
      // Periodic: floor by truncation (g > -1 for points in the box); wrap the seam. g is
      // clamped to [-1, n] first, so the conversion is defined for any q (NaN included: its
      // weight stays NaN and the step reports it).
      const double gp = g > -1.0 ? (g < n ? g : n) : -1.0;
      const int fl = static_cast<int>(gp + 1.0) - 1;
      int p0 = fl < 0 ? fl + n : fl;
      p0 = p0 >= n ? p0 - n : p0;
      p0 = p0 < 0 ? 0 : (p0 > n - 1 ? n - 1 : p0);
      int p1 = p0 + 1 >= n ? 0 : p0 + 1;
      if (block) {  // no seam in a block: its halo holds the nodes across it
        p0 = fl;
        p1 = fl + 1;
      }
      const double pf = g - fl;
      // Walls: clamp g to [0, n-1]; the last pair (n-2, n-1) with f = 1 is node n-1.
      const double gc = g < 0.0 ? 0.0 : (g > top ? top : g);
      int c0 = static_cast<int>(gc);
      c0 = c0 > last_pair ? last_pair : c0;
      const int c1 = n >= 2 ? c0 + 1 : 0;
      const double cf = n >= 2 ? gc - c0 : 0.0;
      i0[k] = periodic ? p0 : c0;
      i1[k] = periodic ? p1 : c1;
      f[k] = periodic ? pf : cf;
      if (block) {
        i0[k] = std::clamp(i0[k] - first, 0, local_n - 1);
        i1[k] = std::clamp(i1[k] - first, 0, local_n - 1);
      }
    }
  }

  void sample_block(const double* x, const double* y, const double* z, int m, double* vx,
                    double* vy, double* vz) const {
    int ix0[kMaxBlock], ix1[kMaxBlock], iy0[kMaxBlock], iy1[kMaxBlock], iz0[kMaxBlock],
        iz1[kMaxBlock];
    double fx[kMaxBlock], fy[kMaxBlock], fz[kMaxBlock];
    block_stencil(x, m, grid, 0, ix0, ix1, fx);
    block_stencil(y, m, grid, 1, iy0, iy1, fy);
    block_stencil(z, m, grid, 2, iz0, iz1, fz);
    // Node indices in 64 bits: lattices of up to 2^34 nodes are accepted, and i + nx j + nxy k
    // overflows an int beyond 2^31 (tests/unit/rwm: test_velocity_sampler_indices).
    const std::int64_t nx = grid.n[0], nxy = nx * grid.n[1];
    const T* const a = ux;
    const T* const b = uy;
    const T* const c = uz;
    const double s = to_si;
    for (int k = 0; k < m; ++k) {
      const std::int64_t r00 = iy0[k] * nx + iz0[k] * nxy, r10 = iy1[k] * nx + iz0[k] * nxy;
      const std::int64_t r01 = iy0[k] * nx + iz1[k] * nxy, r11 = iy1[k] * nx + iz1[k] * nxy;
      const std::int64_t n0 = ix0[k] + r00, n1 = ix1[k] + r00, n2 = ix0[k] + r10, n3 = ix1[k] + r10;
      const std::int64_t n4 = ix0[k] + r01, n5 = ix1[k] + r01, n6 = ix0[k] + r11, n7 = ix1[k] + r11;
      const double gx = 1.0 - fx[k], gy = 1.0 - fy[k], gz = 1.0 - fz[k];
      const double w00 = gy * gz, w10 = fy[k] * gz, w01 = gy * fz[k], w11 = fy[k] * fz[k];
      vx[k] = s * (w00 * (gx * a[n0] + fx[k] * a[n1]) + w10 * (gx * a[n2] + fx[k] * a[n3]) +
                   w01 * (gx * a[n4] + fx[k] * a[n5]) + w11 * (gx * a[n6] + fx[k] * a[n7]));
      vy[k] = s * (w00 * (gx * b[n0] + fx[k] * b[n1]) + w10 * (gx * b[n2] + fx[k] * b[n3]) +
                   w01 * (gx * b[n4] + fx[k] * b[n5]) + w11 * (gx * b[n6] + fx[k] * b[n7]));
      vz[k] = s * (w00 * (gx * c[n0] + fx[k] * c[n1]) + w10 * (gx * c[n2] + fx[k] * c[n3]) +
                   w01 * (gx * c[n4] + fx[k] * c[n5]) + w11 * (gx * c[n6] + fx[k] * c[n7]));
    }
  }
};

using LatticeVelocityField = LatticeVelocityFieldT<double>;
using LatticeVelocityFieldF = LatticeVelocityFieldT<float>;

using VelocitySampler = std::variant<ZeroFlow, ConstantFlow, PlanePoiseuille, UniformShear,
                                     LatticeVelocityField, LatticeVelocityFieldF>;

// True for the lattice samplers (the step kernel then sorts particles by cell now and then).
bool is_lattice_sampler(const VelocitySampler& sampler);

// u at p, for tests, tools and slow paths.
Vec3 velocity_at(const VelocitySampler& sampler, const Vec3& p);

}  // namespace rwmi
