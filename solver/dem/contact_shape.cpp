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
  sample_core_surface(s);
}

namespace {

Vec3 fibonacci_direction(int k, int n) {
  const double z = 1.0 - (2.0 * k + 1.0) / n;
  const double phi = k * M_PI * (3.0 - std::sqrt(5.0));
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return Vec3(r * std::cos(phi), r * std::sin(phi), z);
}

// First crossing of f = 1 on the ray x0 + t u, t > t0 (f(x0 + t0 u) >= 1).
bool first_exit(const CoreView& v, const Vec3& x0, const Vec3& u, double t0, double step,
                double t_max, Vec3& out) {
  for (double t = t0; t < t_max; t += step) {
    if (core_value(v, x0 + (t + step) * u) >= 1.0) continue;
    double lo = t, hi = t + step;  // f(lo) >= 1 > f(hi)
    for (int it = 0; it < 50; ++it) {
      const double mid = 0.5 * (lo + hi);
      (core_value(v, x0 + mid * u) >= 1.0 ? lo : hi) = mid;
    }
    out = x0 + lo * u;
    return true;
  }
  return false;
}

}  // namespace

void sample_core_surface(ContactShape& s, double spacing_fraction) {
  s.surface_samples.clear();
  s.sample_spacing = s.sample_radius = 0.0;
  s.convex_core = false;
  if (s.points.empty()) return;
  const CoreView v = core_view(s, s.points.data());
  const double scale = s.core_scale();
  const int n = static_cast<int>(s.size());
  const int rays = std::max(48, (1536 + n - 1) / n);
  std::vector<Vec3> raw;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < rays; ++k) {
      Vec3 p;
      if (first_exit(v, s.points[i], fibonacci_direction(k, rays), s.inner_radius[i], scale / 128.0,
                     4.0 * scale, p))
        raw.push_back(p);
    }
  double radius = 0.0;
  for (const Vec3& p : raw) radius = std::max(radius, p.norm());
  // Spacing from the body's equivalent radius (elongated cores get more samples), else from
  // the sampled radius.
  const double size = s.volume > 0.0 ? std::min(radius, s.equivalent_radius()) : radius;
  const double h = spacing_fraction * size;
  for (const Vec3& p : raw) {
    bool near = false;
    for (const Vec3& q : s.surface_samples) near = near || (p - q).squaredNorm() < h * h;
    if (!near) s.surface_samples.push_back(p);
  }
  s.sample_spacing = h;
  s.sample_radius = radius;
  // Convexity: every sample below every other sample's tangent plane (outward normal -grad f).
  bool convex = true;
  for (const Vec3& p : s.surface_samples) {
    double f;
    Vec3 g;
    core_value_gradient(v, p, f, g);
    const Vec3 normal = -g.normalized();
    for (const Vec3& q : s.surface_samples) convex = convex && normal.dot(q - p) <= 1e-9 * radius;
  }
  s.convex_core = convex;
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

CoreView core_view(const ContactShape& shape, const Vec3* world_points, const Vec3& position,
                   const Mat3& rotation) {
  CoreView v = core_view(shape, world_points);
  v.samples = shape.surface_samples.data();
  v.sample_count = static_cast<int>(shape.surface_samples.size());
  v.sample_spacing = shape.sample_spacing;
  v.sample_radius = shape.sample_radius;
  v.convex_core = shape.convex_core;
  v.position = position;
  v.rotation = rotation;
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
