// Metaball-plane contact (paper Eqs. 10-11, contact_geometry.hpp): the support point of the core
// towards the wall by Newton, global over non-convex cores with surface samples.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "solver/dem/contact_solver_detail.hpp"

namespace rwmi::dem {
namespace {

using detail::limit_length;

// The support-point problem of one core against the plane normal n: the point of f = 1 whose
// gradient is along n (Eq. 10).
struct SupportProblem {
  const CoreView& c;
  const Vec3& n;
  double max_step = 0.0;
  const ContactSolverOptions& o;
};

// Cold start: the lowest point (along n) of the control points' inner balls.
Vec3 lowest_inner_ball_point(const CoreView& c, const Vec3& n) {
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
}

// Newton on n - nu grad f(x) = 0, f(x) = 1 from x (projected onto the core first), with a
// backtracking line search. On convergence to the near side (nu > 0) writes `point`; counts
// iterations.
bool solve_support(const SupportProblem& s, Vec3 x, Vec3& point, int& iterations) {
  using Vec4 = Eigen::Matrix<double, 4, 1>;
  using Mat4 = Eigen::Matrix<double, 4, 4>;
  const CoreView& c = s.c;
  const Vec3& n = s.n;
  if (!project_onto_core(c, x, s.max_step)) return false;
  double f;
  Vec3 g;
  core_value_gradient(c, x, f, g);
  double nu = n.dot(g) / g.squaredNorm();
  for (int it = 0; it < s.o.max_polish_iterations; ++it) {
    ++iterations;
    const CoreFgh p = core_fgh(c, x);
    Vec4 r;
    r.head<3>() = n - nu * p.g;
    r(3) = p.f - 1.0;
    const double merit = r.squaredNorm();
    if (!std::isfinite(merit)) return false;
    if (r.lpNorm<Eigen::Infinity>() <= s.o.tolerance) {
      if (nu <= 0.0) return false;  // the far side of the core
      point = x;
      return true;
    }
    Mat4 j = Mat4::Zero();
    j.block<3, 3>(0, 0) = -nu * p.h;
    j.block<3, 1>(0, 3) = -p.g;
    j.block<1, 3>(3, 0) = p.g.transpose();
    const Vec4 step = j.partialPivLu().solve(-r);
    if (!step.allFinite()) return false;
    const Vec3 dx = limit_length(step.head<3>(), s.max_step);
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
}

// Global support point (cores with surface samples): the true one is never above the lowest
// sample, so a point above it is a local one; then restart from the lowest distinct samples,
// the lowest converged wins. Cold solves of non-convex cores always try them (regions whose
// minimum lies below the found one by less than the sampling error are not caught by the
// test). Updates out.core_point and, when a point is found for the first time, out.status.
void global_support(const SupportProblem& s, double scale, bool warm, PlaneContact& out) {
  const CoreView& c = s.c;
  const Vec3& n = s.n;
  const Vec3 nb = c.rotation.transpose() * n;
  double lowest_sample = std::numeric_limits<double>::infinity();
  for (int k = 0; k < c.sample_count; ++k)
    lowest_sample = std::min(lowest_sample, nb.dot(c.samples[k]));
  const double origin = n.dot(c.position);
  const double tol = 1e-9 * scale;
  auto height = [&](const Vec3& x) { return n.dot(x) - origin; };
  const bool have_point = out.status != ContactStatus::kApproximate;
  const bool search =
      !have_point || (!warm && !c.convex_core) || height(out.core_point) > lowest_sample + tol;
  if (!search) return;
  thread_local std::vector<std::pair<double, int>> heights;
  heights.clear();
  for (int k = 0; k < c.sample_count; ++k) heights.emplace_back(nb.dot(c.samples[k]), k);
  std::sort(heights.begin(), heights.end());
  std::vector<Vec3> tried;
  const double h2 = 4.0 * c.sample_spacing * c.sample_spacing;
  bool found = have_point;
  Vec3 best = out.core_point;
  for (const auto& [hk, k] : heights) {
    if (static_cast<int>(tried.size()) >= s.o.global_seeds) break;
    const Vec3 start = c.position + c.rotation * c.samples[k];
    bool distinct = true;
    for (const Vec3& t : tried) distinct = distinct && (start - t).squaredNorm() > h2;
    if (!distinct) continue;
    tried.push_back(start);
    if (!solve_support(s, start, out.core_point, out.iterations)) continue;
    if (!found || height(out.core_point) < height(best)) best = out.core_point;
    found = true;
    if (warm && height(best) <= lowest_sample + tol) break;
  }
  out.core_point = best;
  if (found && !have_point)
    out.status = warm ? ContactStatus::kFallback : ContactStatus::kConverged;
}

// Eq. 11: delta = R_s - n.(x_cm - p_w), x_cw = x_cm projected on the plane, x_cp = x_cw + delta/2
// n.
void finish_plane(PlaneContact& out, double rs, const Vec3& wall_point, const Vec3& n) {
  const double distance = n.dot(out.core_point - wall_point);
  out.overlap = rs - distance;
  const Vec3 on_wall = out.core_point - distance * n;
  out.point = on_wall + 0.5 * out.overlap * n;
}

}  // namespace

PlaneContact metaball_plane_contact(const CoreView& c, double rs, const Vec3& wall_point,
                                    const Vec3& n, double scale, const Vec3* warm,
                                    const ContactSolverOptions& o) {
  PlaneContact out;
  out.normal = n;
  const SupportProblem s{c, n, 0.25 * scale, o};
  if (warm && solve_support(s, *warm, out.core_point, out.iterations)) {
    out.status = ContactStatus::kConverged;
  } else if (solve_support(s, lowest_inner_ball_point(c, n), out.core_point, out.iterations)) {
    out.status = warm ? ContactStatus::kFallback : ContactStatus::kConverged;
  } else {
    out.status = ContactStatus::kApproximate;
  }
  if (o.global_search && detail::has_samples(c)) global_support(s, scale, warm != nullptr, out);
  if (out.status == ContactStatus::kApproximate) {
    // Fallback: the lowest inner-ball point projected onto the core.
    Vec3 x = lowest_inner_ball_point(c, n);
    if (!project_onto_core(c, x, s.max_step)) {
      out.status = ContactStatus::kFailed;
      return out;
    }
    out.core_point = x;
  }
  finish_plane(out, rs, wall_point, n);
  return out;
}

}  // namespace rwmi::dem
