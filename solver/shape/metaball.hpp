#pragma once
// Metaball particle shape in its body frame (paper §2.2):
//   f(x) = Σ_i k_i / |x − x_i|²                       (Eq. 3)
//   ∇f(x) = Σ_i −2 k_i (x − x_i) / |x − x_i|⁴          (Eq. 17)
// surface f = 1, inside f > 1, outside f < 1. Control points are stored structure-of-arrays and
// padded to a multiple of kMetaballLanes (or to kMetaballSmall for a shape of at most that many
// points) with zero-weight points placed far away, so that the
// hot loops have a fixed trip count per block and gcc vectorises them without -ffast-math
// (one accumulator per lane, summed at the end). The *_reference functions are the plain
// scalar loops the tests compare against.
//
// At a control point itself f = +inf (and ∇f is undefined); every query below is meant for
// points at a positive distance from all control points, which is always the case on and
// near the surface.
#include <cstddef>
#include <vector>

#include "solver/common/pose.hpp"
#include "solver/common/vec.hpp"

namespace rwmi {

inline constexpr std::size_t kMetaballLanes = 8;
inline constexpr std::size_t kMetaballSmall = 4;  // a shape of at most this many points: one block

struct Aabb {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
  Vec3 centre() const { return 0.5 * (lo + hi); }
  Vec3 extent() const { return hi - lo; }
};

struct ValueGradient {
  double value = 0.0;
  Vec3 gradient = Vec3::Zero();
};

// Result of a segment–surface crossing search on the segment a + t (b − a), t ∈ [0, 1].
struct SurfaceCrossing {
  bool found = false;  // true when |f(point) − 1| < tol was reached
  double t = 0.0;      // segment parameter of `point`
  Vec3 point = Vec3::Zero();
  double value = 0.0;  // f(point)
  int iterations = 0;  // function evaluations spent in the search (bisection or Newton)
};

// Result of projecting a point onto the surface f = 1.
struct SurfaceProjection {
  bool converged = false;  // |f − 1| < tol
  Vec3 point = Vec3::Zero();
  double value = 0.0;
  Vec3 gradient = Vec3::Zero();  // ∇f at `point` (outward normal = −gradient/|gradient|)
  int iterations = 0;
};

class Metaball {
 public:
  Metaball() = default;
  // Throws rwmi::InputError when empty, when a weight is not finite and > 0, or when a
  // centre is not finite. `key` names the JSON path in messages ("particles.shape").
  Metaball(const std::vector<Vec3>& centres, const std::vector<double>& weights,
           const char* key = "shape");

  std::size_t size() const { return count_; }
  Vec3 centre(std::size_t i) const { return Vec3(x_[i], y_[i], z_[i]); }
  double weight(std::size_t i) const { return k_[i]; }
  std::vector<Vec3> centres() const;
  std::vector<double> weights() const;
  // SoA arrays, padded to padded_size() (entries >= size() have weight 0, far away).
  std::size_t padded_size() const { return k_.size(); }
  const double* xs() const { return x_.data(); }
  const double* ys() const { return y_.data(); }
  const double* zs() const { return z_.data(); }
  const double* ks() const { return k_.data(); }

  // Eq. 3, Eq. 17, both at once, and the Hessian
  //   H = Σ k_i [ 8 d dᵀ / r⁶ − 2 I / r⁴ ],  d = x − x_i, r = |d|.
  double value(const Vec3& x) const;
  Vec3 gradient(const Vec3& x) const;
  ValueGradient value_gradient(const Vec3& x) const;
  Mat3 hessian(const Vec3& x) const;
  bool inside(const Vec3& x) const { return value(x) > 1.0; }

  // Scalar reference loops (same maths, no padding, no lanes).
  double value_reference(const Vec3& x) const;
  Vec3 gradient_reference(const Vec3& x) const;

  // Rigorous bounds of the solid {f >= 1} in the body frame:
  // every point with f >= 1 satisfies |x − bounding_centre()| <= bounding_radius(), and lies
  // inside aabb(). Both come from Σ k_i / (R − r_i)² = 1 solved for R (|x − x_j| >= R − r_j).
  Vec3 bounding_centre() const { return bound_centre_; }
  double bounding_radius() const { return bound_radius_; }
  const Aabb& aabb() const { return aabb_; }

  // Algorithm 1: bisection on [outside, inside] with f(outside) < 1 < f(inside), until
  // |f − 1| < tol or max_iterations midpoints. If the ends do not bracket the surface,
  // returns found = false at t = 0.
  SurfaceCrossing crossing_bisection(const Vec3& outside, const Vec3& inside, double tol = 1e-3,
                                     int max_iterations = 200) const;
  // Safeguarded Newton on g(t) = f(a + t(b − a)) − 1 with the same bracket: a Newton step that
  // leaves the current bracket is replaced by a bisection step, so it never does worse than
  // bisection and converges quadratically near the surface.
  SurfaceCrossing crossing_newton(const Vec3& outside, const Vec3& inside, double tol = 1e-3,
                                  int max_iterations = 200) const;
  // First crossing of the surface along a → b for arbitrary end points (both may be outside
  // with the segment passing through the particle): samples `samples` sub-intervals to find
  // the first sign change of f − 1, then refines it with crossing_newton. The returned
  // crossing is an entry (outside → inside) if f(a) < 1, an exit otherwise.
  SurfaceCrossing first_crossing(const Vec3& a, const Vec3& b, int samples = 16, double tol = 1e-3,
                                 int max_iterations = 200) const;

  // Projection onto f = 1 by x ← x + (1 − f) ∇f / |∇f|² (Newton on f along its gradient),
  // each step limited to max_step (default: bounding radius / 4) so far-away starts stay safe.
  SurfaceProjection project_to_surface(const Vec3& x, double tol = 1e-10, int max_iterations = 100,
                                       double max_step = 0.0) const;

  // New shapes. scaled(s): x_i → s x_i, k_i → s² k_i (the surface scales by s).
  // transformed(p): control points mapped by pose p (x_i → p.to_world(x_i)).
  Metaball scaled(double s) const;
  Metaball transformed(const Pose& p) const;

 private:
  void compute_bounds();
  std::size_t count_ = 0;
  std::vector<double> x_, y_, z_, k_;  // SoA, padded
  Vec3 bound_centre_ = Vec3::Zero();
  double bound_radius_ = 0.0;
  Aabb aabb_;
};

// World-frame queries of a posed shape (gradient and Hessian rotated to the world frame).
double value_world(const Metaball& shape, const Pose& pose, const Vec3& world_point);
ValueGradient value_gradient_world(const Metaball& shape, const Pose& pose,
                                   const Vec3& world_point);
// The world AABB of a posed shape: the body bounding sphere moved to the world (cheap and
// rotation-safe; use for broad phase).
Aabb aabb_world(const Metaball& shape, const Pose& pose);

}  // namespace rwmi
