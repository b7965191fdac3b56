#pragma once
// Sampling the surface f = 1 of a metaball, point-to-surface distances, and fitting control
// points and weights so that f = 1 passes through given points (used by the sphero-metaball
// core and by Metaball-Imaging). Residual of a target point t_j, with g = f^{-1/2}:
//   r_j = (g(t_j) − 1) / |∇g(t_j)|     (first-order signed distance to f = 1; unlike
//   (f − 1)/|∇f| it does not vanish when a control point moves onto a target)
// minimised by Levenberg–Marquardt over (x_i, log k_i) (log keeps k_i > 0), the gradient norm
// refreshed every iteration (IRLS), or over k_i alone by non-negative least squares.
#include <vector>

#include "solver/shape/metaball.hpp"

namespace rwmi {

struct SurfaceSample {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::Zero();  // outward unit normal, −∇f/|∇f|
};

// All crossings of f = 1 (|f − 1| < 1e-12) along `directions` rays (Fibonacci sphere) from
// the bounding centre, each ray sampled on `radial_samples` points.
std::vector<SurfaceSample> sample_surface(const Metaball& shape, int directions,
                                          int radial_samples = 128);

// Distance from x to the closest point of f = 1, positive outside, negative inside
// (closest-point iteration: project, then re-project along the current normal).
double signed_distance(const Metaball& shape, const Vec3& x, int iterations = 8);

struct FitOptions {
  // Optional constraint points: residual max(0, d) for points that must be inside and
  // min(0, d) for points that must be outside (d: the distance-like residual above), so the
  // fit cannot grow surface sheets away from the targets.
  std::vector<Vec3> inside_points;
  std::vector<Vec3> outside_points;
  int max_iterations = 60;
  bool fit_positions = true;             // false: weights only (LM over log k)
  double stop_relative_decrease = 1e-7;  // stop when the cost decreases less than this
};

struct FitReport {
  double rms = 0.0;      // rms of r_j after the fit
  double max_abs = 0.0;  // max |r_j|
  int iterations = 0;
};

// Moves `shape`'s control points and weights to fit `targets` (points on the wanted surface).
FitReport fit_metaball(Metaball& shape, const std::vector<Vec3>& targets,
                       const FitOptions& options = {});

// Weights alone by non-negative least squares (Lawson–Hanson) of f(t_j) = 1 with rows scaled by
// 1/|∇f(t_j)| of the current shape; points whose weight goes to 0 are dropped (at least one is
// kept). Returns the new shape.
Metaball fit_weights_nnls(const Metaball& shape, const std::vector<Vec3>& targets);

}  // namespace rwmi
