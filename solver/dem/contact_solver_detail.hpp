#pragma once
// Internal pieces of the sphero-metaball contact solver (contact_geometry.hpp), shared by its
// translation units: contact_pair.cpp (the metaball-metaball driver and fallback chain),
// contact_seed_search.cpp (stages 1-2 from control-point seeds, the global search from surface
// samples), contact_polish.cpp (stage 3, exact closest points) and contact_plane.cpp
// (metaball-plane). Not part of the DEM's interface.
#include <cmath>
#include <limits>
#include <vector>

#include "solver/dem/contact_geometry.hpp"

namespace rwmi::dem::detail {

// A pair of control points (i on core 0, j on core 1) and the gaps between their balls.
struct ControlPair {
  int i = 0, j = 0;
  double inner_gap = std::numeric_limits<double>::infinity();  // between B(x_i, sqrt k_i)
  double outer_gap = std::numeric_limits<double>::infinity();  // between enclosing balls
};

inline Vec3 limit_length(const Vec3& v, double max_length) {
  const double n = v.norm();
  return n > max_length ? Vec3(v * (max_length / n)) : v;
}

inline bool finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Unit normal from body 0 to body 1 at core points a (on 0) and b (on 1) with gradients g0, g1.
inline Vec3 pair_normal(const Vec3& g0, const Vec3& g1) {
  return (g1.normalized() - g0.normalized()).normalized();
}

// Eq. 9 (n from body 0 to body 1): delta = R_s0 + R_s1 - gap, x_cp = a + (R_s0 - delta/2) n.
inline void finish_pair(PairContact& c, double rs0, double rs1) {
  c.overlap = rs0 + rs1 - c.core_gap;
  c.point = c.a + (rs0 - 0.5 * c.overlap) * c.normal;
}

inline bool has_samples(const CoreView& c) {
  return c.samples != nullptr && c.sample_count > 0;
}

// ---- contact_seed_search.cpp: stages 1-2 (Eqs. 6-8) and the global search ----

// The control-point pair with the closest inner balls; outer_gap: the smallest gap between
// any two enclosing balls.
ControlPair closest_control_pair(const CoreView& c0, const CoreView& c1);
// Control-point pairs ordered by the gap of their inner balls (closest first), at most
// `count`, keeping only those within `window` of the closest.
std::vector<ControlPair> control_pairs(const CoreView& c0, const CoreView& c1, int count,
                                       double window);
// Stages 1-2 from one control-point seed: kApproximate with the estimate, or kFailed.
PairContact estimate_from_seed(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                               double scale, const ContactSolverOptions& o,
                               const ControlPair& seed);
// Non-convex cores with samples: whether the global search applies to the pair.
bool use_global_search(const CoreView& c0, const CoreView& c1, const ContactSolverOptions& o);
// Whether a pair closer than the warm solution c may exist (samples beyond its tangent planes
// within reach of the other core).
bool closer_pair_possible(const CoreView& c0, const CoreView& c1, const PairContact& c,
                          double scale);
// Polish from the closest distinct surface-sample pairs; `best` gets the smallest converged
// signed gap, `sample_bound` the smallest sample-pair distance; false when no seed converged.
// With an `incumbent` (a warm solution), only candidates that could beat it are polished.
bool global_pair_search(const CoreView& c0, const CoreView& c1, double scale,
                        const ContactSolverOptions& o, PairContact& best, double& sample_bound,
                        int& iterations, const PairContact* incumbent = nullptr);

// ---- contact_polish.cpp: stage 3 ----

// Newton on the Lagrange conditions of the closest-point problem from c.a, c.b, c.lambda, c.mu;
// on success sets a, b, lambda, mu, normal and core_gap. Counts iterations in c.iterations.
bool polish(const CoreView& c0, const CoreView& c1, double scale, const ContactSolverOptions& o,
            PairContact& c);
// Stage 3 with safeguards: Newton; alternating closest points then Newton; alternation alone.
bool polish_safeguarded(const CoreView& c0, const CoreView& c1, double scale,
                        const ContactSolverOptions& o, PairContact& c);
// Initial Lagrange multipliers for points a, b already on (or near) the cores.
void multipliers_from_points(const CoreView& c0, const CoreView& c1, PairContact& c);

}  // namespace rwmi::dem::detail
