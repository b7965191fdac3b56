// Stage 3 of the metaball-metaball contact (contact_geometry.hpp): exact closest points of two
// cores by Newton on the Lagrange conditions of min |a - b|^2 s.t. f0(a) = 1, f1(b) = 1,
// safeguarded by alternating closest-point projections.
// gcc 12 reports a false -Wuninitialized inside Eigen's AVX-512 reduction (_mm512_extractf64x4_pd)
// of the 8x8 LU's pivot search; silenced for this file.
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <Eigen/Dense>
#include <cmath>

#include "solver/dem/contact_solver_detail.hpp"

namespace rwmi::dem::detail {
namespace {

using Vec8 = Eigen::Matrix<double, 8, 1>;
using Mat8 = Eigen::Matrix<double, 8, 8>;

// Jacobian of the residual (a - b - lambda grad f0(a), b - a - mu grad f1(b), f0(a) - 1,
// f1(b) - 1) with respect to (a, b, lambda, mu).
Mat8 lagrange_jacobian(double lam, double mu, const CoreFgh& p0, const CoreFgh& p1) {
  Mat8 j = Mat8::Zero();
  j.block<3, 3>(0, 0) = Mat3::Identity() - lam * p0.h;
  j.block<3, 3>(0, 3) = -Mat3::Identity();
  j.block<3, 1>(0, 6) = -p0.g;
  j.block<3, 3>(3, 0) = -Mat3::Identity();
  j.block<3, 3>(3, 3) = Mat3::Identity() - mu * p1.h;
  j.block<3, 1>(3, 7) = -p1.g;
  j.block<1, 3>(6, 0) = p0.g.transpose();
  j.block<1, 3>(7, 3) = p1.g.transpose();
  return j;
}

// Closest point x on core c to p: Newton on x - p - nu grad f(x) = 0, f(x) = 1 from x (on or
// near the surface), with a line search; returns false when it does not converge.
bool closest_point_on_core(const CoreView& c, const Vec3& p, double scale, double tol, Vec3& x) {
  using Vec4 = Eigen::Matrix<double, 4, 1>;
  using Mat4 = Eigen::Matrix<double, 4, 4>;
  double f;
  Vec3 g;
  core_value_gradient(c, x, f, g);
  double nu = (x - p).dot(g) / g.squaredNorm();
  const double inv_l2 = 1.0 / (scale * scale);
  for (int it = 0; it < 40; ++it) {
    const CoreFgh q = core_fgh(c, x);
    Vec4 r;
    r.head<3>() = x - p - nu * q.g;
    r(3) = q.f - 1.0;
    const double merit = r.head<3>().squaredNorm() * inv_l2 + r(3) * r(3);
    if (!std::isfinite(merit)) return false;
    if (r.head<3>().lpNorm<Eigen::Infinity>() <= tol * scale && std::abs(r(3)) <= tol) return true;
    Mat4 j = Mat4::Zero();
    j.block<3, 3>(0, 0) = Mat3::Identity() - nu * q.h;
    j.block<3, 1>(0, 3) = -q.g;
    j.block<1, 3>(3, 0) = q.g.transpose();
    const Vec4 step = j.partialPivLu().solve(-r);
    if (!step.allFinite()) return false;
    const Vec3 dx = limit_length(step.head<3>(), 0.25 * scale);
    double alpha = 1.0;
    for (int ls = 0; ls < 12; ++ls, alpha *= 0.5) {
      double ft;
      Vec3 gt;
      core_value_gradient(c, x + alpha * dx, ft, gt);
      const Vec3 rt = x + alpha * dx - p - (nu + alpha * step(3)) * gt;
      if (rt.squaredNorm() * inv_l2 + (ft - 1.0) * (ft - 1.0) < (1.0 - 1e-4 * alpha) * merit) break;
    }
    x += alpha * dx;
    nu += alpha * step(3);
  }
  return false;
}

// Alternating closest points (a <- closest on core 0 to b, b <- closest on core 1 to a): the
// distance never increases; linear convergence. Returns false if a projection fails.
bool alternate(const CoreView& c0, const CoreView& c1, double scale, int rounds, PairContact& c) {
  for (int k = 0; k < rounds; ++k) {
    ++c.iterations;
    if (!closest_point_on_core(c1, c.a, scale, 1e-12, c.b)) return false;
    if (!closest_point_on_core(c0, c.b, scale, 1e-12, c.a)) return false;
  }
  return true;
}

}  // namespace

// Stage 3: Newton on the Lagrange conditions of the closest-point problem.
bool polish(const CoreView& c0, const CoreView& c1, double scale, const ContactSolverOptions& o,
            PairContact& c) {
  const double max_step = 0.25 * scale;
  const double inv_l2 = 1.0 / (scale * scale);
  Vec3 a = c.a, b = c.b;
  double lam = c.lambda, mu = c.mu;
  CoreFgh p0 = core_fgh(c0, a), p1 = core_fgh(c1, b);
  for (int it = 0; it < o.max_polish_iterations; ++it) {
    ++c.iterations;
    Vec8 r;
    r.segment<3>(0) = a - b - lam * p0.g;
    r.segment<3>(3) = b - a - mu * p1.g;
    r(6) = p0.f - 1.0;
    r(7) = p1.f - 1.0;
    const double merit = r.head<6>().squaredNorm() * inv_l2 + r(6) * r(6) + r(7) * r(7);
    if (!std::isfinite(merit)) return false;
    if (r.head<6>().lpNorm<Eigen::Infinity>() <= o.tolerance * scale &&
        std::abs(r(6)) <= o.tolerance && std::abs(r(7)) <= o.tolerance) {
      if (p0.g.dot(p1.g) >= 0.0) return false;  // not a pair of facing points
      if (lam * mu < 0.0) return false;         // b beyond core 1's far side (or a beyond core 0's)
      c.a = a;
      c.b = b;
      c.lambda = lam;
      c.mu = mu;
      c.normal = pair_normal(p0.g, p1.g);
      c.core_gap = (b - a).dot(c.normal);
      return true;
    }
    const Vec8 step = lagrange_jacobian(lam, mu, p0, p1).partialPivLu().solve(-r);
    if (!step.allFinite()) return false;
    const Vec3 da = limit_length(step.segment<3>(0), max_step);
    const Vec3 db = limit_length(step.segment<3>(3), max_step);
    // Backtracking on the residual; the accepted trial's f, grad, Hessian are reused by the
    // next iteration.
    double alpha = 1.0;
    for (int ls = 0; ls < 12; ++ls, alpha *= 0.5) {
      const Vec3 at = a + alpha * da, bt = b + alpha * db;
      const double lt = lam + alpha * step(6), mt = mu + alpha * step(7);
      const CoreFgh q0 = core_fgh(c0, at), q1 = core_fgh(c1, bt);
      const double m =
          ((at - bt - lt * q0.g).squaredNorm() + (bt - at - mt * q1.g).squaredNorm()) * inv_l2 +
          (q0.f - 1.0) * (q0.f - 1.0) + (q1.f - 1.0) * (q1.f - 1.0);
      if (m < (1.0 - 1e-4 * alpha) * merit || ls == 11) {
        a = at;
        b = bt;
        lam = lt;
        mu = mt;
        p0 = q0;
        p1 = q1;
        break;
      }
    }
  }
  return false;
}

// Initial Lagrange multipliers for points a, b already on (or near) the cores.
void multipliers_from_points(const CoreView& c0, const CoreView& c1, PairContact& c) {
  double f0, f1;
  Vec3 g0, g1;
  core_value_gradient(c0, c.a, f0, g0);
  core_value_gradient(c1, c.b, f1, g1);
  c.lambda = (c.a - c.b).dot(g0) / g0.squaredNorm();
  c.mu = (c.b - c.a).dot(g1) / g1.squaredNorm();
}

// Stage 3 with safeguards: Newton (quadratic); if it fails, alternating closest points (robust,
// monotone) to bring the pair close, then Newton again; then alternation alone to convergence.
bool polish_safeguarded(const CoreView& c0, const CoreView& c1, double scale,
                        const ContactSolverOptions& o, PairContact& c) {
  PairContact trial = c;
  if (polish(c0, c1, scale, o, trial)) {
    c = trial;
    return true;
  }
  c.iterations = trial.iterations;
  if (!alternate(c0, c1, scale, 6, c)) return false;
  multipliers_from_points(c0, c1, c);
  trial = c;
  if (polish(c0, c1, scale, o, trial)) {
    c = trial;
    return true;
  }
  c.iterations = trial.iterations;
  for (int k = 0; k < 40; ++k) {
    const Vec3 a_old = c.a, b_old = c.b;
    if (!alternate(c0, c1, scale, 1, c)) return false;
    if ((c.a - a_old).norm() + (c.b - b_old).norm() <= 1e-9 * scale) {
      double f0, f1;
      Vec3 g0, g1;
      core_value_gradient(c0, c.a, f0, g0);
      core_value_gradient(c1, c.b, f1, g1);
      multipliers_from_points(c0, c1, c);
      if (c.lambda * c.mu < 0.0 || g0.dot(g1) >= 0.0) return false;
      c.normal = pair_normal(g0, g1);
      c.core_gap = (c.b - c.a).dot(c.normal);
      return true;
    }
  }
  return false;
}

}  // namespace rwmi::dem::detail
