#pragma once
// The contact representation of a body's shape: a sphero-metaball (paper §2.2, refs 27, 29),
// i.e. a core metaball f_c(x) = sum_i k_i / |x - x_i|^2 whose solid {f_c >= 1} is dilated by a
// sphere of radius R_s. Control points are given in the body's principal frame with the centre
// of mass at the origin (the frame RigidBodies integrates in), together with the mass
// properties per unit density and the transform from the shape file's own frame.
//
// CoreView is a world-frame view of a posed core (control points already rotated and
// translated) that the contact kernels below evaluate with f, its gradient and its Hessian.
#include <Eigen/Geometry>
#include <vector>

#include "solver/common/vec.hpp"

namespace rwmi::dem {

struct ContactShape {
  std::vector<Vec3> points;     // core control points, principal frame, centroid at origin [m]
  std::vector<double> weights;  // core weights k_i [m^2]
  double dilation = 0.0;        // R_s [m]
  double volume = 0.0;          // body volume [m^3]
  Vec3 inertia_per_density = Vec3::Zero();  // principal moments / density [m^5]
  double bounding_radius = 0.0;             // of the dilated body, about the origin [m]
  // Pose of the shape file's frame inside the principal frame: x_principal = R x_shape + t.
  Eigen::Quaterniond shape_to_principal = Eigen::Quaterniond::Identity();
  Vec3 shape_origin_in_principal = Vec3::Zero();
  // Derived per control point: the core contains B(x_i, sqrt(k_i)) and is contained in the union
  // of B(x_i, sqrt(n k_i)) (outside every such ball each of the n terms is < 1/n).
  std::vector<double> inner_radius;
  std::vector<double> outer_radius;
  // Core-surface samples (f = 1) in the principal frame, roughly uniform with spacing
  // sample_spacing, for the global cold start of the contact solver (contact_geometry.hpp);
  // sample_radius = max |sample| (the core's radius about the origin, to sampling accuracy);
  // convex_core: no sample lies outside another sample's tangent plane (then every local
  // closest-point pair is the global one).
  std::vector<Vec3> surface_samples;
  double sample_spacing = 0.0;
  double sample_radius = 0.0;
  bool convex_core = false;

  std::size_t size() const { return points.size(); }
  double equivalent_radius() const;  // (3 V / 4 pi)^(1/3)
  // Length scale for the solver tolerances: the radius of the core's enclosing balls.
  double core_scale() const;
};

// Fills inner_radius, outer_radius and bounding_radius from points, weights and dilation
// (bounding radius = max_i |x_i| + sqrt(n k_i) + R_s, a rigorous bound), and the surface
// samples (sample_core_surface).
void finish_contact_shape(ContactShape& shape);

// Surface samples of the core: rays from every control point x_i (which lies inside, f -> inf),
// the first crossing of f = 1 by marching (step core_scale/128) and bisection, then greedy
// thinning to a spacing of `spacing_fraction` x the body's equivalent radius (or the sampled
// core radius if smaller or without a volume): about 300-900 samples for 0.12; sets
// surface_samples, sample_spacing, sample_radius, convex_core.
void sample_core_surface(ContactShape& shape, double spacing_fraction = 0.12);

// A sphere of the given radius as a one-point core (k = (radius - R_s)^2) dilated by R_s,
// with exact volume and inertia. dilation_fraction = R_s / radius in (0, 1).
ContactShape make_sphere_contact_shape(double radius, double dilation_fraction = 0.5);

// A core from explicit control points (in any frame) and weights with given mass properties
// (volume, centroid and principal inertia per density with their axes as columns of `axes`).
// The points are moved into the principal frame.
ContactShape make_contact_shape(const std::vector<Vec3>& points, const std::vector<double>& weights,
                                double dilation, double volume, const Vec3& centroid,
                                const Mat3& axes, const Vec3& principal_inertia_per_density);

// World-frame view of a posed core.
struct CoreView {
  const Vec3* points = nullptr;
  const double* weights = nullptr;
  const double* inner_radius = nullptr;
  const double* outer_radius = nullptr;
  int count = 0;
  // Optional (core_view with a pose): the shape's surface samples in its body frame and the
  // pose x_world = position + rotation x_body; without them the contact solver falls back to
  // control-point seeds only.
  const Vec3* samples = nullptr;
  int sample_count = 0;
  double sample_spacing = 0.0;
  double sample_radius = 0.0;
  bool convex_core = false;
  Vec3 position = Vec3::Zero();
  Mat3 rotation = Mat3::Identity();
};

// Writes the world positions of shape's control points for pose (position, rotation).
void pose_core_points(const ContactShape& shape, const Vec3& position, const Mat3& rotation,
                      Vec3* out);
CoreView core_view(const ContactShape& shape, const Vec3* world_points);
// The same with the body pose (world_points = position + rotation x shape.points), which lets
// the contact solver use the shape's surface samples (global cold starts, global checks).
CoreView core_view(const ContactShape& shape, const Vec3* world_points, const Vec3& position,
                   const Mat3& rotation);

struct CoreFgh {
  double f = 0.0;
  Vec3 g = Vec3::Zero();
  Mat3 h = Mat3::Zero();
};

// f, grad f (Eq. 17) and Hessian H = sum k_i [8 d d^T / r^6 - 2 I / r^4] of a core at x.
inline CoreFgh core_fgh(const CoreView& c, const Vec3& x) {
  CoreFgh out;
  double hxx = 0, hyy = 0, hzz = 0, hxy = 0, hxz = 0, hyz = 0, diag = 0;
  for (int i = 0; i < c.count; ++i) {
    const Vec3 d = x - c.points[i];
    const double inv = 1.0 / d.squaredNorm();
    const double t = c.weights[i] * inv;  // k / r^2
    const double t2 = t * inv;            // k / r^4
    const double t3 = 8.0 * t2 * inv;     // 8 k / r^6
    out.f += t;
    out.g -= (2.0 * t2) * d;
    diag += 2.0 * t2;
    hxx += t3 * d.x() * d.x();
    hyy += t3 * d.y() * d.y();
    hzz += t3 * d.z() * d.z();
    hxy += t3 * d.x() * d.y();
    hxz += t3 * d.x() * d.z();
    hyz += t3 * d.y() * d.z();
  }
  out.h << hxx - diag, hxy, hxz, hxy, hyy - diag, hyz, hxz, hyz, hzz - diag;
  return out;
}

inline double core_value(const CoreView& c, const Vec3& x) {
  double f = 0.0;
  for (int i = 0; i < c.count; ++i) f += c.weights[i] / (x - c.points[i]).squaredNorm();
  return f;
}

inline void core_value_gradient(const CoreView& c, const Vec3& x, double& f, Vec3& g) {
  f = 0.0;
  g.setZero();
  for (int i = 0; i < c.count; ++i) {
    const Vec3 d = x - c.points[i];
    const double inv = 1.0 / d.squaredNorm();
    const double t = c.weights[i] * inv;
    f += t;
    g -= (2.0 * t * inv) * d;
  }
}

// Projection onto f = 1 along the gradient: Newton on f^(-1/2) = 1,
// x <- x + 2 f (1 - sqrt f) grad f / |grad f|^2 (to first order the step (1 - f) grad f/|grad f|^2
// of Eq. 8, but exact for a one-point core), each step at most max_step long. Returns true
// when |f - 1| < tol.
bool project_onto_core(const CoreView& c, Vec3& x, double max_step, double tol = 1e-12,
                       int max_iterations = 30);

}  // namespace rwmi::dem
