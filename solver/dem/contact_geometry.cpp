#include "solver/dem/contact_geometry.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace rwmi::dem {
namespace {

struct ControlPair {
  int i = 0, j = 0;
  double inner_gap = std::numeric_limits<double>::infinity();  // between B(x_i, sqrt k_i)
  double outer_gap = std::numeric_limits<double>::infinity();  // between enclosing balls
};

ControlPair closest_control_pair(const CoreView& c0, const CoreView& c1) {
  ControlPair best;
  for (int i = 0; i < c0.count; ++i) {
    for (int j = 0; j < c1.count; ++j) {
      const double d = (c1.points[j] - c0.points[i]).norm();
      const double inner = d - c0.inner_radius[i] - c1.inner_radius[j];
      if (inner < best.inner_gap) {
        best.inner_gap = inner;
        best.i = i;
        best.j = j;
      }
      best.outer_gap = std::min(best.outer_gap, d - c0.outer_radius[i] - c1.outer_radius[j]);
    }
  }
  return best;
}

Vec3 limit_length(const Vec3& v, double max_length) {
  const double n = v.norm();
  return n > max_length ? Vec3(v * (max_length / n)) : v;
}

bool finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Stage 1 (Eqs. 6-7): Newton-Raphson on grad(f0 + f1) = 0 with a backtracking line search.
bool saddle_newton(const CoreView& c0, const CoreView& c1, double scale,
                   const ContactSolverOptions& o, Vec3& x, int& iterations) {
  const double max_step = 0.25 * scale;
  for (int it = 0; it < o.max_saddle_iterations; ++it) {
    ++iterations;
    const CoreFgh a = core_fgh(c0, x), b = core_fgh(c1, x);
    if (!(a.f + b.f > o.c_tol)) return false;  // Eq. 6 constraint: wandered off to infinity
    const Vec3 g = a.g + b.g;
    const double g_scale = a.g.norm() + b.g.norm();
    if (g.norm() <= 1e-12 * g_scale) return true;
    const Eigen::FullPivLU<Mat3> lu(a.h + b.h);
    if (!lu.isInvertible()) return false;
    const Vec3 step = limit_length(lu.solve(-g), max_step);
    if (!finite(step)) return false;
    const double merit = g.squaredNorm();
    double alpha = 1.0;
    for (int ls = 0; ls < 12; ++ls, alpha *= 0.5) {
      double f0, f1;
      Vec3 g0, g1;
      core_value_gradient(c0, x + alpha * step, f0, g0);
      core_value_gradient(c1, x + alpha * step, f1, g1);
      if ((g0 + g1).squaredNorm() < (1.0 - 1e-4 * alpha) * merit) break;
    }
    x += alpha * step;
    if (alpha * step.norm() <= o.tolerance * scale) return true;
  }
  return false;
}

// Control-point pairs ordered by the gap of their inner balls (closest first), at most
// `count`, keeping only those within `window` of the closest.
std::vector<ControlPair> control_pairs(const CoreView& c0, const CoreView& c1, int count,
                                       double window) {
  std::vector<ControlPair> all;
  for (int i = 0; i < c0.count; ++i)
    for (int j = 0; j < c1.count; ++j) {
      ControlPair p;
      p.i = i;
      p.j = j;
      p.inner_gap = (c1.points[j] - c0.points[i]).norm() - c0.inner_radius[i] - c1.inner_radius[j];
      all.push_back(p);
    }
  const std::size_t keep = std::min<std::size_t>(count, all.size());
  std::partial_sort(
      all.begin(), all.begin() + keep, all.end(), [](const ControlPair& a, const ControlPair& b) {
        return a.inner_gap < b.inner_gap ||
               (a.inner_gap == b.inner_gap && (a.i < b.i || (a.i == b.i && a.j < b.j)));
      });
  all.resize(keep);
  while (all.size() > 1 && all.back().inner_gap > all.front().inner_gap + window) all.pop_back();
  return all;
}

// Cold start of stage 1 on the segment between a pair of control points.
Vec3 saddle_seed(const CoreView& c0, const CoreView& c1, const ControlPair& p) {
  const Vec3 x0 = c0.points[p.i], x1 = c1.points[p.j];
  const double w0 = std::cbrt(c0.weights[p.i]), w1 = std::cbrt(c1.weights[p.j]);
  return x0 + (w0 / (w0 + w1)) * (x1 - x0);
}

// Unit normal from body 0 to body 1 at core points a (on 0) and b (on 1).
Vec3 pair_normal(const Vec3& g0, const Vec3& g1) {
  return (g1.normalized() - g0.normalized()).normalized();
}

void finish_pair(PairContact& c, double rs0, double rs1) {
  c.overlap = rs0 + rs1 - c.core_gap;  // Eq. 9
  c.point = c.a + (rs0 - 0.5 * c.overlap) * c.normal;
}

// Stage 3: Newton on the Lagrange conditions of the closest-point problem.
bool polish(const CoreView& c0, const CoreView& c1, double scale, const ContactSolverOptions& o,
            PairContact& c) {
  using Vec8 = Eigen::Matrix<double, 8, 1>;
  using Mat8 = Eigen::Matrix<double, 8, 8>;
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
      c.a = a;
      c.b = b;
      c.lambda = lam;
      c.mu = mu;
      c.normal = pair_normal(p0.g, p1.g);
      c.core_gap = (b - a).dot(c.normal);
      return true;
    }
    Mat8 j = Mat8::Zero();
    j.block<3, 3>(0, 0) = Mat3::Identity() - lam * p0.h;
    j.block<3, 3>(0, 3) = -Mat3::Identity();
    j.block<3, 1>(0, 6) = -p0.g;
    j.block<3, 3>(3, 0) = -Mat3::Identity();
    j.block<3, 3>(3, 3) = Mat3::Identity() - mu * p1.h;
    j.block<3, 1>(3, 7) = -p1.g;
    j.block<1, 3>(6, 0) = p0.g.transpose();
    j.block<1, 3>(7, 3) = p1.g.transpose();
    const Vec8 step = j.partialPivLu().solve(-r);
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
      c.normal = pair_normal(g0, g1);
      c.core_gap = (c.b - c.a).dot(c.normal);
      return true;
    }
  }
  return false;
}

}  // namespace

PairContact estimate_from_seed(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                               double scale, const ContactSolverOptions& o,
                               const ControlPair& seed);

bool cores_may_touch(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                     double margin) {
  return closest_control_pair(c0, c1).outer_gap <= rs0 + rs1 + margin;
}

PairContact metaball_pair_estimate(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                                   double scale, const ContactSolverOptions& o) {
  return estimate_from_seed(c0, rs0, c1, rs1, scale, o, closest_control_pair(c0, c1));
}

PairContact estimate_from_seed(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                               double scale, const ContactSolverOptions& o,
                               const ControlPair& seed) {
  PairContact c;
  Vec3 x = saddle_seed(c0, c1, seed);
  if (!saddle_newton(c0, c1, scale, o, x, c.iterations)) return c;
  // Eq. 8: steps along each gradient from x_m onto f = 1 (project_onto_core).
  double f0, f1;
  Vec3 g0, g1;
  core_value_gradient(c0, x, f0, g0);
  core_value_gradient(c1, x, f1, g1);
  c.a = x;
  c.b = x;
  if (!project_onto_core(c0, c.a, 0.25 * scale) || !project_onto_core(c1, c.b, 0.25 * scale))
    return c;
  // Eq. 9 with n from 0 to 1 and the sign of the gap from the side x_m lies on.
  const Vec3 towards1 = (g1.normalized() - g0.normalized()).normalized();
  const Vec3 d = c.b - c.a;
  const double len = d.norm();
  const double sign = d.dot(towards1) >= 0.0 ? 1.0 : -1.0;
  c.normal = len > 1e-14 * scale ? Vec3(sign * d / len) : towards1;
  c.core_gap = sign * len;
  multipliers_from_points(c0, c1, c);
  finish_pair(c, rs0, rs1);
  c.status = ContactStatus::kApproximate;
  return c;
}

PairContact metaball_pair_contact(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                                  double scale, const PairGuess* warm,
                                  const ContactSolverOptions& o) {
  int iterations = 0;
  if (warm && warm->valid && o.polish) {
    PairContact c;
    c.a = warm->a;
    c.b = warm->b;
    c.lambda = warm->lambda;
    c.mu = warm->mu;
    const double previous_gap = (warm->b - warm->a).norm();
    if (polish(c0, c1, scale, o, c) && std::abs(c.core_gap) <= previous_gap + 0.25 * scale) {
      finish_pair(c, rs0, rs1);
      c.status = ContactStatus::kConverged;
      return c;
    }
    iterations = c.iterations;
  }
  // Cold start from up to options.seeds control-point pairs (non-convex cores can have several
  // local closest-point pairs); the smallest polished gap wins.
  PairContact best;
  bool have_best = false;
  PairContact best_estimate;
  for (const ControlPair& seed : control_pairs(c0, c1, o.seeds, scale)) {
    PairContact estimate = estimate_from_seed(c0, rs0, c1, rs1, scale, o, seed);
    iterations += estimate.iterations;
    if (estimate.status == ContactStatus::kFailed) continue;
    if (best_estimate.status == ContactStatus::kFailed ||
        estimate.core_gap < best_estimate.core_gap)
      best_estimate = estimate;
    if (!o.polish) continue;
    PairContact c = estimate;
    c.iterations = 0;
    const bool ok = polish_safeguarded(c0, c1, scale, o, c);
    iterations += c.iterations;
    if (ok &&
        (c.core_gap <= estimate.core_gap + 1e-9 * scale ||
         (estimate.core_gap < 0.0 && std::abs(c.core_gap - estimate.core_gap) <= 0.25 * scale))) {
      if (!have_best || c.core_gap < best.core_gap) {
        best = c;
        have_best = true;
      }
    }
  }
  if (have_best) {
    finish_pair(best, rs0, rs1);
    best.status = (warm && warm->valid) ? ContactStatus::kFallback : ContactStatus::kConverged;
    best.iterations = iterations;
    return best;
  }
  best_estimate.iterations = iterations;
  return best_estimate;  // kApproximate (the paper's Eq. 8 estimate) or kFailed
}

PlaneContact metaball_plane_contact(const CoreView& c, double rs, const Vec3& wall_point,
                                    const Vec3& n, double scale, const Vec3* warm,
                                    const ContactSolverOptions& o) {
  using Vec4 = Eigen::Matrix<double, 4, 1>;
  using Mat4 = Eigen::Matrix<double, 4, 4>;
  PlaneContact out;
  out.normal = n;
  const double max_step = 0.25 * scale;
  auto cold_start = [&]() {
    int best = 0;
    double lowest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < c.count; ++i) {
      const double h = n.dot(c.points[i]) - c.inner_radius[i];
      if (h < lowest) {
        lowest = h;
        best = i;
      }
    }
    return Vec3(c.points[best] - c.inner_radius[best] * n);
  };
  // Newton on n - nu grad f(x) = 0, f(x) = 1 (the point whose gradient is along n, Eq. 10).
  auto solve = [&](Vec3 x) {
    if (!project_onto_core(c, x, max_step)) return false;
    double f;
    Vec3 g;
    core_value_gradient(c, x, f, g);
    double nu = n.dot(g) / g.squaredNorm();
    for (int it = 0; it < o.max_polish_iterations; ++it) {
      ++out.iterations;
      const CoreFgh p = core_fgh(c, x);
      Vec4 r;
      r.head<3>() = n - nu * p.g;
      r(3) = p.f - 1.0;
      const double merit = r.squaredNorm();
      if (!std::isfinite(merit)) return false;
      if (r.lpNorm<Eigen::Infinity>() <= o.tolerance) {
        if (nu <= 0.0) return false;  // the far side of the particle
        out.core_point = x;
        return true;
      }
      Mat4 j = Mat4::Zero();
      j.block<3, 3>(0, 0) = -nu * p.h;
      j.block<3, 1>(0, 3) = -p.g;
      j.block<1, 3>(3, 0) = p.g.transpose();
      const Vec4 step = j.partialPivLu().solve(-r);
      if (!step.allFinite()) return false;
      const Vec3 dx = limit_length(step.head<3>(), max_step);
      double alpha = 1.0;
      for (int ls = 0; ls < 12; ++ls, alpha *= 0.5) {
        double ft;
        Vec3 gt;
        core_value_gradient(c, x + alpha * dx, ft, gt);
        const Vec4 rt(n.x() - (nu + alpha * step(3)) * gt.x(),
                      n.y() - (nu + alpha * step(3)) * gt.y(),
                      n.z() - (nu + alpha * step(3)) * gt.z(), ft - 1.0);
        if (rt.squaredNorm() < (1.0 - 1e-4 * alpha) * merit) break;
      }
      x += alpha * dx;
      nu += alpha * step(3);
    }
    return false;
  };
  if (warm && solve(*warm)) {
    out.status = ContactStatus::kConverged;
  } else if (solve(cold_start())) {
    out.status = warm ? ContactStatus::kFallback : ContactStatus::kConverged;
  } else {
    // Fallback: the lowest inner-ball point projected onto the core.
    Vec3 x = cold_start();
    if (!project_onto_core(c, x, max_step)) return out;
    out.core_point = x;
    out.status = ContactStatus::kApproximate;
  }
  const double distance = n.dot(out.core_point - wall_point);  // Eq. 11
  out.overlap = rs - distance;
  const Vec3 on_wall = out.core_point - distance * n;
  out.point = on_wall + 0.5 * out.overlap * n;
  return out;
}

}  // namespace rwmi::dem
