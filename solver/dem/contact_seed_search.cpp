// Cold starts of the metaball-metaball contact (contact_geometry.hpp): stages 1-2 (Eqs. 6-8)
// from control-point seeds, and the global search from the shapes' surface samples that
// non-convex cores need (several local closest-point pairs), with the check of a warm solution.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/dem/contact_solver_detail.hpp"

namespace rwmi::dem::detail {
namespace {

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

// Cold start of stage 1 on the segment between a pair of control points.
Vec3 saddle_seed(const CoreView& c0, const CoreView& c1, const ControlPair& p) {
  const Vec3 x0 = c0.points[p.i], x1 = c1.points[p.j];
  const double w0 = std::cbrt(c0.weights[p.i]), w1 = std::cbrt(c1.weights[p.j]);
  return x0 + (w0 / (w0 + w1)) * (x1 - x0);
}

}  // namespace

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

// ---- Global cold start from the shapes' surface samples (non-convex cores) ----

namespace {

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

// Each culled sample's closest partner on the other core, both ways, sorted by distance
// (ties by index).
void closest_sample_pairs(const std::vector<Vec3>& s0, const std::vector<Vec3>& s1,
                          std::vector<SamplePair>& pairs) {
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
}

// The sample-pair search in progress: culled samples, the distinctness radii h0, h1 (two
// spacings), the samples' error allowance (half a spacing), the seeds polished so far.
struct SampleSearch {
  const std::vector<Vec3>& s0;
  const std::vector<Vec3>& s1;
  double h0 = 0.0, h1 = 0.0, allowance = 0.0, sample_bound = 0.0, scale = 0.0;
  int seeds = 0;
  const PairContact* incumbent = nullptr;
  std::vector<SamplePair> chosen{};
};

enum class Verdict { kPolish, kSkip, kStop };

// What to do with the next candidate (sorted by distance). With an incumbent: stop once no
// candidate can beat its gap (or enough seeds), skip its own neighbourhood. Without: stop after
// `seeds` seeds, unless none reached the sample bound (then up to 4x as many). Candidates
// closer than h0 and h1 to a chosen one on both sides are skipped.
Verdict judge(const SampleSearch& s, const SamplePair& cand, bool found, double best_gap) {
  const double d = std::sqrt(cand.d2);
  const int chosen = static_cast<int>(s.chosen.size());
  if (s.incumbent) {
    const double gap = s.incumbent->core_gap;
    // Sorted: no later candidate beats the incumbent.
    if (d > gap + s.allowance || chosen >= s.seeds) return Verdict::kStop;
    if ((s.s0[cand.p] - s.incumbent->a).squaredNorm() <= s.h0 * s.h0 &&
        (s.s1[cand.q] - s.incumbent->b).squaredNorm() <= s.h1 * s.h1)
      return Verdict::kSkip;
  } else if (chosen >= s.seeds) {
    // Enough seeds, unless none reached the sample bound (the global basin was missed).
    if (found && best_gap <= s.sample_bound + 1e-9 * s.scale) return Verdict::kStop;
    if (chosen >= 4 * s.seeds) return Verdict::kStop;
  }
  bool distinct = true;
  for (const SamplePair& c : s.chosen)
    distinct = distinct && ((s.s0[cand.p] - s.s0[c.p]).squaredNorm() > s.h0 * s.h0 ||
                            (s.s1[cand.q] - s.s1[c.q]).squaredNorm() > s.h1 * s.h1);
  return distinct ? Verdict::kPolish : Verdict::kSkip;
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

}  // namespace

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
                        int& iterations, const PairContact* incumbent) {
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
  closest_sample_pairs(s0, s1, pairs);
  sample_bound = std::sqrt(pairs.front().d2);
  SampleSearch search{s0, s1};
  search.h0 = 2.0 * c0.sample_spacing;
  search.h1 = 2.0 * c1.sample_spacing;
  search.allowance = allowance;
  search.sample_bound = sample_bound;
  search.scale = scale;
  search.seeds = o.global_seeds;
  search.incumbent = incumbent;
  bool found = false;
  for (const SamplePair& cand : pairs) {
    const Verdict v = judge(search, cand, found, found ? best.core_gap : 0.0);
    if (v == Verdict::kStop) break;
    if (v == Verdict::kSkip) continue;
    search.chosen.push_back(cand);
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

}  // namespace rwmi::dem::detail
