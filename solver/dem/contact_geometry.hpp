#pragma once
// Contact geometry of sphero-metaballs (paper §2.2, Eqs. 6-11).
//
// Metaball-metaball, in three stages:
//  1. Eqs. 6-7: Newton-Raphson on grad(f0 + f1) = 0 for the point x_m between the cores, with
//     a backtracking line search on |grad(f0 + f1)|^2, a step limit and the constraint
//     f0 + f1 > c_tol (a run that wanders off is a failure). Cold start: on the segment between
//     the pair of control points whose inner balls B(x_i, sqrt k_i) are closest, at the
//     stationary point of the two one-point terms (r0/r1 = (k0/k1)^(1/3)).
//  2. Eq. 8: x_c0 = x_m + q0 grad f0(x_m), q0 from a first-order Taylor expansion, iterated
//     to f0(x_c0) = 1 (same for x_c1). The expansion is of f^(-1/2) rather than f (same to
//     first order near the surface, exact for a one-point core; the plain Taylor step of f
//     overshoots through small cores from far away).
//  3. Polish to the exact closest points a, b of the two cores: Newton on the Lagrange
//     conditions of min |a - b|^2 s.t. f0(a) = 1, f1(b) = 1,
//        a - b = lambda grad f0(a),  b - a = mu grad f1(b),  f0(a) = 1,  f1(b) = 1,
//     (8 unknowns), line search on the residual. lambda, mu > 0 when the cores are apart and < 0
//     when they intersect (then a, b are the deepest points, a signed distance). Warm start:
//     the caller stores a, b (in the body frames), lambda, mu of the previous step per pair.
//  Fallback chain: warm polish -> cold stage 1-2 + polish -> stage 1-2 estimate alone
//  (status kApproximate, counted) -> nothing (status kFailed, no contact).
//  Non-convex cores (ContactShape::convex_core false) viewed with their pose and surface
//  samples: the cold start is global instead: the samples of each core within reach of the
//  other are paired, and the polish runs from the closest distinct sample pairs (smallest
//  converged gap wins; more seeds while it is above the closest sample distance). A warm
//  solution can be checked (PairGuess::global_check; DemSystem: every
//  ContactSolverOptions::global_check_interval steps per pair, staggered): if a sample of core 0
//  lies beyond the tangent plane at a (or one of core 1 beyond the plane at b) within the gap
//  of the other core's sample ball, a closer pair may exist; then the sample pairs outside the
//  warm pair's own neighbourhood whose distance is below its gap plus half a sample spacing
//  are polished too (at most global_seeds; the smaller gap wins). Convex pairs, or views
//  without samples, use the control-point seeds as before.
// Then Eq. 9 with n pointing from body 0 to body 1 (the paper's n points the other way):
//   delta = R_s0 + R_s1 - gap,  x_cp = x_c0 + (R_s0 - delta/2) n.
//
// Metaball-plane (Eqs. 10-11): the core point x_cm with outward normal -n_w (the support
// point towards the wall), by Newton on the Lagrange conditions of min n_w.x s.t. f(x) = 1,
// then x_cw = its projection on the plane, delta = R_s - n_w.(x_cm - p_w), x_cp = x_cw +
// delta/2 n_w. Warm-started from the previous step's point per (body, wall). With surface
// samples the result is global: if the support point found lies above the lowest sample
// (so it is a local support point of a non-convex core), the Newton restarts from the lowest
// distinct samples and the lowest converged point wins.
#include "solver/dem/contact_shape.hpp"

namespace rwmi::dem {

enum class ContactStatus { kConverged = 0, kFallback = 1, kApproximate = 2, kFailed = 3 };

struct ContactSolverOptions {
  int max_saddle_iterations = 40;
  int max_polish_iterations = 100;
  double tolerance = 1e-10;  // residuals, relative to the core length scale
  double c_tol = 1e-8;       // Eq. 6: f0 + f1 must stay above this
  bool polish = true;        // stage 3 (exact closest points)
  int seeds = 8;             // cold starts from this many closest control-point pairs
  // Non-convex cores with surface samples (CoreView with a pose): cold starts from the closest
  // distinct surface-sample pairs, and a global check of warm solutions (see above).
  bool global_search = true;
  int global_seeds = 6;
  // DemSystem: a pair's warm solution gets the global check every this many steps (staggered
  // over the pairs; a deeper region appears only as fast as the bodies move).
  int global_check_interval = 10;
};

struct PairGuess {
  bool valid = false;
  Vec3 a = Vec3::Zero();  // world, on core 0
  Vec3 b = Vec3::Zero();  // world, on core 1
  double lambda = 0.0, mu = 0.0;
  bool global_check = true;  // check the warm solution for a closer pair (non-convex cores)
};

struct PairContact {
  ContactStatus status = ContactStatus::kFailed;
  double overlap = 0.0;                     // delta; negative = gap between the dilated surfaces
  double core_gap = 0.0;                    // signed distance between the cores
  Vec3 normal = Vec3::UnitX();              // unit, from body 0 towards body 1
  Vec3 point = Vec3::Zero();                // x_cp
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();  // closest core points (world)
  double lambda = 0.0, mu = 0.0;
  int iterations = 0;  // Newton iterations of all stages
};

// Cheap exclusion test: false when the dilated cores cannot touch (distance between the unions
// of enclosing balls > R_s0 + R_s1 + margin).
bool cores_may_touch(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                     double margin = 0.0);

PairContact metaball_pair_contact(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                                  double length_scale, const PairGuess* warm,
                                  const ContactSolverOptions& options = {});

// Stages 1-2 only (the paper's estimate); exposed for tests and as the fallback.
PairContact metaball_pair_estimate(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                                   double length_scale, const ContactSolverOptions& options = {});

struct PlaneContact {
  ContactStatus status = ContactStatus::kFailed;
  double overlap = 0.0;            // delta = R_s - distance of the core from the plane
  Vec3 normal = Vec3::UnitZ();     // the plane normal (from the wall into the domain)
  Vec3 point = Vec3::Zero();       // x_cp (Eq. 11)
  Vec3 core_point = Vec3::Zero();  // x_cm (world)
  int iterations = 0;
};

// Plane through wall_point with unit normal wall_normal pointing into the domain.
PlaneContact metaball_plane_contact(const CoreView& c, double rs, const Vec3& wall_point,
                                    const Vec3& wall_normal, double length_scale,
                                    const Vec3* warm_core_point,
                                    const ContactSolverOptions& options = {});

}  // namespace rwmi::dem
