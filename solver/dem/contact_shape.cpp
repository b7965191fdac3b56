#include "solver/dem/contact_shape.hpp"

#include <algorithm>
#include <cmath>

namespace rwmi::dem {

double ContactShape::equivalent_radius() const {
  return std::cbrt(3.0 * volume / (4.0 * M_PI));
}

double ContactShape::core_scale() const {
  double r = 0.0;
  for (std::size_t i = 0; i < size(); ++i) r = std::max(r, points[i].norm() + outer_radius[i]);
  return r;
}

void finish_contact_shape(ContactShape& s) {
  const double n = static_cast<double>(s.points.size());
  s.inner_radius.resize(s.size());
  s.outer_radius.resize(s.size());
  s.bounding_radius = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.inner_radius[i] = std::sqrt(s.weights[i]);
    s.outer_radius[i] = std::sqrt(n * s.weights[i]);
    s.bounding_radius = std::max(s.bounding_radius, s.points[i].norm() + s.outer_radius[i]);
  }
  s.bounding_radius += s.dilation;
}

ContactShape make_sphere_contact_shape(double radius, double dilation_fraction) {
  ContactShape s;
  s.dilation = dilation_fraction * radius;
  const double core = radius - s.dilation;
  s.points = {Vec3::Zero()};
  s.weights = {core * core};
  s.volume = 4.0 / 3.0 * M_PI * radius * radius * radius;
  s.inertia_per_density = Vec3::Constant(0.4 * s.volume * radius * radius);
  finish_contact_shape(s);
  return s;
}

ContactShape make_contact_shape(const std::vector<Vec3>& points, const std::vector<double>& weights,
                                double dilation, double volume, const Vec3& centroid,
                                const Mat3& axes, const Vec3& principal_inertia_per_density) {
  ContactShape s;
  Mat3 a = axes;
  if (a.determinant() < 0) a.col(2) *= -1.0;  // keep a proper rotation
  const Mat3 to_principal = a.transpose();
  for (const Vec3& p : points) s.points.push_back(to_principal * (p - centroid));
  s.weights = weights;
  s.dilation = dilation;
  s.volume = volume;
  s.inertia_per_density = principal_inertia_per_density;
  s.shape_to_principal = Eigen::Quaterniond(to_principal);
  s.shape_origin_in_principal = -(to_principal * centroid);
  finish_contact_shape(s);
  return s;
}

void pose_core_points(const ContactShape& shape, const Vec3& position, const Mat3& rotation,
                      Vec3* out) {
  for (std::size_t i = 0; i < shape.size(); ++i) out[i] = position + rotation * shape.points[i];
}

CoreView core_view(const ContactShape& shape, const Vec3* world_points) {
  CoreView v;
  v.points = world_points;
  v.weights = shape.weights.data();
  v.inner_radius = shape.inner_radius.data();
  v.outer_radius = shape.outer_radius.data();
  v.count = static_cast<int>(shape.size());
  return v;
}

bool project_onto_core(const CoreView& c, Vec3& x, double max_step, double tol,
                       int max_iterations) {
  for (int it = 0; it < max_iterations; ++it) {
    double f;
    Vec3 g;
    core_value_gradient(c, x, f, g);
    if (std::abs(f - 1.0) < tol) return true;
    const double g2 = g.squaredNorm();
    if (!(g2 > 0.0) || !std::isfinite(g2)) return false;
    // Newton on f^(-1/2) = 1 (linear in the distance for a one-point core, so it neither
    // overshoots from far outside nor stalls): step 2 f (1 - sqrt f) grad f / |grad f|^2.
    Vec3 step = (2.0 * f * (1.0 - std::sqrt(f)) / g2) * g;
    const double len = step.norm();
    if (len > max_step) step *= max_step / len;
    x += step;
  }
  return false;
}

}  // namespace rwmi::dem
