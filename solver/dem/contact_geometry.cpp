#include "solver/dem/contact_geometry.hpp"

#include <Eigen/Dense>
#include <algorithm>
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
      if (lam * mu < 0.0) return false;         // b beyond core 1's far side (or a beyond core 0's)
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
      if (c.lambda * c.mu < 0.0 || g0.dot(g1) >= 0.0) return false;
      c.normal = pair_normal(g0, g1);
      c.core_gap = (c.b - c.a).dot(c.normal);
      return true;
    }
  }
  return false;
}

// ---- Global cold start from the shapes' surface samples (non-convex cores) ----

bool has_samples(const CoreView& c) {
  return c.samples != nullptr && c.sample_count > 0;
}

// World positions of the samples of `c` within `reach` of the point `centre`.
void samples_near(const CoreView& c, const Vec3& centre, double reach, std::vector<Vec3>& out) {
  out.clear();
  const Vec3 local = c.rotation.transpose() * (centre - c.position);
  for (int k = 0; k < c.sample_count; ++k)
    if ((c.samples[k] - local).squaredNorm() <= reach * reach)
      out.push_back(c.position + c.rotation * c.samples[k]);
}

struct SamplePair {
  double d2 = 0.0;
  int p = 0, q = 0;  // indices into the culled sample lists of core 0 and core 1
};

// Smallest of the signed gaps of the stationary pairs reached by the polish from the closest
// distinct sample pairs (each sample's closest partner, both ways; candidates closer than two
// spacings to an earlier one on both sides are skipped). `sample_bound` gets the smallest
// sample-pair distance (>= the true distance, up to the samples' own error); returns false
// when no seed converged.
// With an `incumbent` (a warm solution), only candidates that could beat it are polished:
// sample distance below its gap plus the samples' error allowance (half a spacing), and not in
// its own neighbourhood (both ends within two spacings of its a, b), at most global_seeds.
bool global_pair_search(const CoreView& c0, const CoreView& c1, double scale,
                        const ContactSolverOptions& o, PairContact& best, double& sample_bound,
                        int& iterations, const PairContact* incumbent = nullptr) {
  thread_local std::vector<Vec3> s0, s1;
  thread_local std::vector<SamplePair> pairs;
  // Rigorous upper bound on the core distance: the closest pair of inner balls (each inside
  // its core). A point of core 0 in the closest pair lies within r1 + bound of core 1's centre.
  const double bound = std::max(0.0, closest_control_pair(c0, c1).inner_gap);
  const double r0 = c0.sample_radius + c0.sample_spacing, r1 = c1.sample_radius + c1.sample_spacing;
  const double allowance = 0.5 * (c0.sample_spacing + c1.sample_spacing);
  const double extra = incumbent ? std::max(0.0, incumbent->core_gap) + 2.0 * allowance : 0.0;
  samples_near(c0, c1.position, r1 + std::max(bound, extra) + c0.sample_spacing, s0);
  samples_near(c1, c0.position, r0 + std::max(bound, extra) + c1.sample_spacing, s1);
  if (s0.empty() || s1.empty()) return false;
  pairs.clear();
  std::vector<SamplePair> best_of_q(s1.size(), SamplePair{std::numeric_limits<double>::infinity()});
  for (std::size_t p = 0; p < s0.size(); ++p) {
    SamplePair bp{std::numeric_limits<double>::infinity()};
    for (std::size_t q = 0; q < s1.size(); ++q) {
      const double d2 = (s0[p] - s1[q]).squaredNorm();
      if (d2 < bp.d2) bp = {d2, static_cast<int>(p), static_cast<int>(q)};
      if (d2 < best_of_q[q].d2) best_of_q[q] = {d2, static_cast<int>(p), static_cast<int>(q)};
    }
    pairs.push_back(bp);
  }
  pairs.insert(pairs.end(), best_of_q.begin(), best_of_q.end());
  std::sort(pairs.begin(), pairs.end(), [](const SamplePair& a, const SamplePair& b) {
    return a.d2 < b.d2 || (a.d2 == b.d2 && (a.p < b.p || (a.p == b.p && a.q < b.q)));
  });
  sample_bound = std::sqrt(pairs.front().d2);
  const double h0 = 2.0 * c0.sample_spacing, h1 = 2.0 * c1.sample_spacing;
  std::vector<SamplePair> chosen;
  bool found = false;
  for (const SamplePair& cand : pairs) {
    const double d = std::sqrt(cand.d2);
    if (incumbent) {
      const double gap = incumbent->core_gap;
      // Sorted: no later candidate beats the incumbent.
      if (d > gap + allowance || static_cast<int>(chosen.size()) >= o.global_seeds) break;
      if ((s0[cand.p] - incumbent->a).squaredNorm() <= h0 * h0 &&
          (s1[cand.q] - incumbent->b).squaredNorm() <= h1 * h1)
        continue;
    } else if (static_cast<int>(chosen.size()) >= o.global_seeds) {
      // Enough seeds, unless none reached the sample bound (the global basin was missed).
      if (found && best.core_gap <= sample_bound + 1e-9 * scale) break;
      if (static_cast<int>(chosen.size()) >= 4 * o.global_seeds) break;
    }
    bool distinct = true;
    for (const SamplePair& c : chosen)
      distinct = distinct && ((s0[cand.p] - s0[c.p]).squaredNorm() > h0 * h0 ||
                              (s1[cand.q] - s1[c.q]).squaredNorm() > h1 * h1);
    if (!distinct) continue;
    chosen.push_back(cand);
    PairContact c;
    c.a = s0[cand.p];
    c.b = s1[cand.q];
    multipliers_from_points(c0, c1, c);
    const bool ok = polish_safeguarded(c0, c1, scale, o, c);
    iterations += c.iterations;
    if (ok && (!found || c.core_gap < best.core_gap)) {
      best = c;
      found = true;
    }
  }
  return found;
}

// Cheap pre-check of a warm solution with closest points a, b and normal n (0 -> 1): if every
// point of core 0 is below the plane through a normal to n and every point of core 1 above the
// plane through b, the distance is at least n.(b - a). So a closer pair needs a point beyond
// one of the planes that is also within the gap of the other core (of its enclosing sample
// ball). Checked on the samples (to their spacing).
bool beyond_plane_near(const CoreView& c, const Vec3& point, const Vec3& n, const Vec3& other,
                       double reach, double scale) {
  const Vec3 nb = c.rotation.transpose() * n;
  const Vec3 pb = c.rotation.transpose() * (point - c.position);
  const Vec3 ob = c.rotation.transpose() * (other - c.position);
  const double level = nb.dot(pb) + 1e-9 * scale;
  for (int k = 0; k < c.sample_count; ++k)
    if (nb.dot(c.samples[k]) > level && (c.samples[k] - ob).squaredNorm() < reach * reach)
      return true;
  return false;
}

bool closer_pair_possible(const CoreView& c0, const CoreView& c1, const PairContact& c,
                          double scale) {
  const double gap = std::max(0.0, c.core_gap);
  return beyond_plane_near(c0, c.a, c.normal, c1.position,
                           c1.sample_radius + c1.sample_spacing + gap + c0.sample_spacing, scale) ||
         beyond_plane_near(c1, c.b, -c.normal, c0.position,
                           c0.sample_radius + c0.sample_spacing + gap + c1.sample_spacing, scale);
}

bool use_global_search(const CoreView& c0, const CoreView& c1, const ContactSolverOptions& o) {
  return o.global_search && has_samples(c0) && has_samples(c1) &&
         !(c0.convex_core && c1.convex_core);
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

namespace {

// Cold start from up to options.seeds control-point pairs (stages 1-2, then the polish): the
// smallest polished gap wins; else the best stage 1-2 estimate (kApproximate) or kFailed.
PairContact control_point_cold_start(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                                     double scale, const ContactSolverOptions& o, bool have_warm,
                                     int& iterations) {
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
    // Two convex cores that are apart have a single closest-point pair: the first converged
    // one (from the closest seed) is the global one, the other seeds cannot improve on it.
    if (have_best && best.core_gap > 0.0 && c0.convex_core && c1.convex_core) break;
  }
  if (have_best) {
    finish_pair(best, rs0, rs1);
    best.status = have_warm ? ContactStatus::kFallback : ContactStatus::kConverged;
    best.iterations = iterations;
    return best;
  }
  best_estimate.iterations = iterations;
  return best_estimate;  // kApproximate (the paper's Eq. 8 estimate) or kFailed
}

}  // namespace

PairContact metaball_pair_contact(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                                  double scale, const PairGuess* warm,
                                  const ContactSolverOptions& o) {
  int iterations = 0;
  const bool have_warm = warm && warm->valid;
  const bool global = o.polish && use_global_search(c0, c1, o);
  if (have_warm && o.polish) {
    PairContact c;
    c.a = warm->a;
    c.b = warm->b;
    c.lambda = warm->lambda;
    c.mu = warm->mu;
    const double previous_gap = (warm->b - warm->a).norm();
    if (polish(c0, c1, scale, o, c) && std::abs(c.core_gap) <= previous_gap + 0.25 * scale) {
      // Non-convex cores: the tracked pair may have become a local one (a deeper region came
      // into reach); then the global search, and the smaller gap wins.
      iterations = c.iterations;
      PairContact g;
      double bound = 0.0;
      if (global && warm->global_check && closer_pair_possible(c0, c1, c, scale) &&
          global_pair_search(c0, c1, scale, o, g, bound, iterations, &c) &&
          g.core_gap < c.core_gap - 1e-9 * scale)
        c = g;
      finish_pair(c, rs0, rs1);
      c.status = ContactStatus::kConverged;
      c.iterations = iterations;
      return c;
    }
    iterations = c.iterations;
  }
  if (global) {
    // Global cold start from the closest surface-sample pairs (non-convex cores have several
    // local closest-point pairs; control-point seeds can miss the global one).
    PairContact g;
    double bound = 0.0;
    const bool found = global_pair_search(c0, c1, scale, o, g, bound, iterations);
    if (found && g.core_gap >= 0.0) {
      finish_pair(g, rs0, rs1);
      g.status = have_warm ? ContactStatus::kFallback : ContactStatus::kConverged;
      g.iterations = iterations;
      return g;
    }
    // Intersecting cores (or no converged seed): also the control-point seeds; deepest wins.
    PairContact c = control_point_cold_start(c0, rs0, c1, rs1, scale, o, have_warm, iterations);
    if (found && (c.status == ContactStatus::kFailed || c.status == ContactStatus::kApproximate ||
                  g.core_gap < c.core_gap)) {
      finish_pair(g, rs0, rs1);
      g.status = have_warm ? ContactStatus::kFallback : ContactStatus::kConverged;
      c = g;
    }
    c.iterations = iterations;
    return c;
  }
  return control_point_cold_start(c0, rs0, c1, rs1, scale, o, have_warm, iterations);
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
    out.status = ContactStatus::kApproximate;
  }
  if (o.global_search && has_samples(c)) {
    // Global support point: the true one is never above the lowest sample, so a point above it
    // is a local one; restart from the lowest distinct samples, the lowest converged wins.
    const Vec3 nb = c.rotation.transpose() * n;
    double lowest_sample = std::numeric_limits<double>::infinity();
    for (int k = 0; k < c.sample_count; ++k)
      lowest_sample = std::min(lowest_sample, nb.dot(c.samples[k]));
    const double origin = n.dot(c.position);
    const double tol = 1e-9 * scale;
    auto height = [&](const Vec3& x) { return n.dot(x) - origin; };
    const bool have_point = out.status != ContactStatus::kApproximate;
    // Cold solves always try the lowest distinct samples (regions whose minimum lies below
    // the found one by less than the sampling error are not caught by the test above).
    if (!have_point || (!warm && !c.convex_core) || height(out.core_point) > lowest_sample + tol) {
      thread_local std::vector<std::pair<double, int>> heights;
      heights.clear();
      for (int k = 0; k < c.sample_count; ++k) heights.emplace_back(nb.dot(c.samples[k]), k);
      std::sort(heights.begin(), heights.end());
      std::vector<Vec3> tried;
      const double h2 = 4.0 * c.sample_spacing * c.sample_spacing;
      bool found = have_point;
      Vec3 best = out.core_point;
      for (const auto& [hk, k] : heights) {
        if (static_cast<int>(tried.size()) >= o.global_seeds) break;
        const Vec3 start = c.position + c.rotation * c.samples[k];
        bool distinct = true;
        for (const Vec3& t : tried) distinct = distinct && (start - t).squaredNorm() > h2;
        if (!distinct) continue;
        tried.push_back(start);
        if (!solve(start)) continue;
        if (!found || height(out.core_point) < height(best)) best = out.core_point;
        found = true;
        if (warm && height(best) <= lowest_sample + tol) break;
      }
      out.core_point = best;
      if (found && !have_point)
        out.status = warm ? ContactStatus::kFallback : ContactStatus::kConverged;
    }
  }
  if (out.status == ContactStatus::kApproximate) {
    // Fallback: the lowest inner-ball point projected onto the core.
    Vec3 x = cold_start();
    if (!project_onto_core(c, x, max_step)) {
      out.status = ContactStatus::kFailed;
      return out;
    }
    out.core_point = x;
  }
  const double distance = n.dot(out.core_point - wall_point);  // Eq. 11
  out.overlap = rs - distance;
  const Vec3 on_wall = out.core_point - distance * n;
  out.point = on_wall + 0.5 * out.overlap * n;
  return out;
}

}  // namespace rwmi::dem
