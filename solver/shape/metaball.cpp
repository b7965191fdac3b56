#include "solver/shape/metaball.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "solver/common/error.hpp"

namespace rwmi {
namespace {

// Zero-weight padding points sit this far away: 1/r² ~ 1e-100 and 1/r⁴ ~ 1e-200 stay normal
// doubles (no overflow, no denormal slow path) and contribute exactly 0 through k = 0.
constexpr double kPaddingCoordinate = 1e50;

// Largest R > max_i r_i with Σ k_i / (R − r_i)² = 1 (the left side decreases from +inf to 0).
double solve_bound(const std::vector<double>& offsets, const std::vector<double>& weights) {
  double r_max = -std::numeric_limits<double>::infinity();
  double k_sum = 0.0;
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    r_max = std::max(r_max, offsets[i]);
    k_sum += weights[i];
  }
  double lo = r_max, hi = r_max + std::sqrt(k_sum);  // at hi every term <= k_i/k_sum
  for (int it = 0; it < 200 && hi - lo > 1e-13 * (1.0 + std::abs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    double s = 0.0;
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      const double d = mid - offsets[i];
      s += weights[i] / (d * d);
    }
    (s > 1.0 ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace

Metaball::Metaball(const std::vector<Vec3>& centres, const std::vector<double>& weights,
                   const char* key) {
  if (centres.empty())
    throw InputError(std::string(key) + ".points", "[]", "at least one control point");
  if (centres.size() != weights.size())
    throw InputError(std::string(key) + ".weights", std::to_string(weights.size()) + " values",
                     "one weight per control point (" + std::to_string(centres.size()) + ")");
  for (std::size_t i = 0; i < centres.size(); ++i) {
    if (!(std::isfinite(weights[i]) && weights[i] > 0.0))
      throw InputError(std::string(key) + ".weights[" + std::to_string(i) + "]",
                       format_number(weights[i]), "a finite number > 0");
    if (!centres[i].allFinite())
      throw InputError(std::string(key) + ".points[" + std::to_string(i) + "]", "non-finite",
                       "finite coordinates");
  }
  count_ = centres.size();
  const std::size_t padded = count_ <= kMetaballSmall
                                 ? kMetaballSmall
                                 : (count_ + kMetaballLanes - 1) / kMetaballLanes * kMetaballLanes;
  x_.assign(padded, kPaddingCoordinate);
  y_.assign(padded, kPaddingCoordinate);
  z_.assign(padded, kPaddingCoordinate);
  k_.assign(padded, 0.0);
  for (std::size_t i = 0; i < count_; ++i) {
    x_[i] = centres[i].x();
    y_[i] = centres[i].y();
    z_[i] = centres[i].z();
    k_[i] = weights[i];
  }
  compute_bounds();
}

std::vector<Vec3> Metaball::centres() const {
  std::vector<Vec3> out(count_);
  for (std::size_t i = 0; i < count_; ++i) out[i] = centre(i);
  return out;
}

std::vector<double> Metaball::weights() const {
  return {k_.begin(), k_.begin() + count_};
}

void Metaball::compute_bounds() {
  const std::vector<double> w = weights();
  double k_sum = 0.0;
  Vec3 c = Vec3::Zero();
  for (std::size_t i = 0; i < count_; ++i) {
    c += w[i] * centre(i);
    k_sum += w[i];
  }
  bound_centre_ = c / k_sum;
  std::vector<double> offsets(count_);
  for (std::size_t i = 0; i < count_; ++i) offsets[i] = (centre(i) - bound_centre_).norm();
  bound_radius_ = solve_bound(offsets, w);
  // Per axis: |x − x_i| >= |x_a − x_{i,a}|, so f <= Σ k_i / (X − x_{i,a})² beyond every x_{i,a}.
  for (int a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < count_; ++i) offsets[i] = centre(i)[a];
    aabb_.hi[a] = solve_bound(offsets, w);
    for (std::size_t i = 0; i < count_; ++i) offsets[i] = -centre(i)[a];
    aabb_.lo[a] = -solve_bound(offsets, w);
  }
}

namespace {

// Eq. 3 over n padded points in blocks of L lanes (one accumulator per lane).
template <std::size_t L>
double sum_value(const double* __restrict x, const double* __restrict y, const double* __restrict z,
                 const double* __restrict k, std::size_t n, const Vec3& p) {
  const double px = p.x(), py = p.y(), pz = p.z();
  double acc[L] = {};
  for (std::size_t b = 0; b < n; b += L) {
    for (std::size_t l = 0; l < L; ++l) {
      const double dx = px - x[b + l], dy = py - y[b + l], dz = pz - z[b + l];
      acc[l] += k[b + l] / (dx * dx + dy * dy + dz * dz);
    }
  }
  double f = 0.0;
  for (std::size_t l = 0; l < L; ++l) f += acc[l];
  return f;
}

// Eqs. 3 and 17 together, the same way.
template <std::size_t L>
ValueGradient sum_value_gradient(const double* __restrict x, const double* __restrict y,
                                 const double* __restrict z, const double* __restrict k,
                                 std::size_t n, const Vec3& p) {
  const double px = p.x(), py = p.y(), pz = p.z();
  double af[L] = {}, ax[L] = {}, ay[L] = {}, az[L] = {};
  for (std::size_t b = 0; b < n; b += L) {
    for (std::size_t l = 0; l < L; ++l) {
      const double dx = px - x[b + l], dy = py - y[b + l], dz = pz - z[b + l];
      const double inv_r2 = 1.0 / (dx * dx + dy * dy + dz * dz);
      const double term = k[b + l] * inv_r2;      // Eq. 3 term
      const double slope = -2.0 * term * inv_r2;  // Eq. 17: −2k/r⁴
      af[l] += term;
      ax[l] += slope * dx;
      ay[l] += slope * dy;
      az[l] += slope * dz;
    }
  }
  ValueGradient out;
  for (std::size_t l = 0; l < L; ++l) {
    out.value += af[l];
    out.gradient += Vec3(ax[l], ay[l], az[l]);
  }
  return out;
}

}  // namespace

// Shapes of up to kMetaballSmall points (the sphere, A-C) are padded to that many only, the
// rest to blocks of kMetaballLanes: a two-point shape then costs half a block, not a whole one.
double Metaball::value(const Vec3& p) const {
  const std::size_t n = k_.size();
  if (n == kMetaballSmall)
    return sum_value<kMetaballSmall>(x_.data(), y_.data(), z_.data(), k_.data(), n, p);
  return sum_value<kMetaballLanes>(x_.data(), y_.data(), z_.data(), k_.data(), n, p);
}

ValueGradient Metaball::value_gradient(const Vec3& p) const {
  const std::size_t n = k_.size();
  if (n == kMetaballSmall)
    return sum_value_gradient<kMetaballSmall>(x_.data(), y_.data(), z_.data(), k_.data(), n, p);
  return sum_value_gradient<kMetaballLanes>(x_.data(), y_.data(), z_.data(), k_.data(), n, p);
}

Vec3 Metaball::gradient(const Vec3& p) const {
  return value_gradient(p).gradient;
}

Mat3 Metaball::hessian(const Vec3& p) const {
  Mat3 h = Mat3::Zero();
  for (std::size_t i = 0; i < count_; ++i) {
    const Vec3 d = p - centre(i);
    const double inv_r2 = 1.0 / d.squaredNorm();
    const double inv_r4 = inv_r2 * inv_r2;
    h += k_[i] * (8.0 * inv_r4 * inv_r2 * (d * d.transpose()) - 2.0 * inv_r4 * Mat3::Identity());
  }
  return h;
}

double Metaball::value_reference(const Vec3& p) const {
  double f = 0.0;
  for (std::size_t i = 0; i < count_; ++i) f += k_[i] / (p - centre(i)).squaredNorm();
  return f;
}

Vec3 Metaball::gradient_reference(const Vec3& p) const {
  Vec3 g = Vec3::Zero();
  for (std::size_t i = 0; i < count_; ++i) {
    const Vec3 d = p - centre(i);
    const double r2 = d.squaredNorm();
    g += -2.0 * k_[i] * d / (r2 * r2);
  }
  return g;
}

namespace {

// Refines a bracket of g(t) = f(a + t d) − 1 with g(t_out) < 0 < g(t_in) (t_out may lie on
// either side of t_in). newton = false is Algorithm 1; newton = true is the safeguarded form.
SurfaceCrossing refine_bracket(const Metaball& m, const Vec3& a, const Vec3& d, double t_out,
                               double t_in, double tol, int max_iterations, bool newton) {
  SurfaceCrossing out;
  double t = 0.5 * (t_out + t_in);
  for (int it = 1; it <= max_iterations; ++it) {
    const Vec3 x = a + t * d;
    double g, slope = 0.0;
    if (newton) {
      const ValueGradient vg = m.value_gradient(x);
      g = vg.value - 1.0;
      slope = vg.gradient.dot(d);
    } else {
      g = m.value(x) - 1.0;
    }
    out.iterations = it;
    out.t = t;
    out.point = x;
    out.value = g + 1.0;
    if (std::abs(g) < tol) {
      out.found = true;
      return out;
    }
    (g < 0.0 ? t_out : t_in) = t;
    const double mid = 0.5 * (t_out + t_in);
    if (newton && slope != 0.0) {
      const double step = t - g / slope;
      const double lo = std::min(t_out, t_in), hi = std::max(t_out, t_in);
      t = (step > lo && step < hi) ? step : mid;
    } else {
      t = mid;
    }
    if (t_out == t_in) break;  // bracket collapsed to one double
  }
  return out;
}

}  // namespace

SurfaceCrossing Metaball::crossing_bisection(const Vec3& outside, const Vec3& inside, double tol,
                                             int max_iterations) const {
  if (!(value(outside) < 1.0 && value(inside) > 1.0)) return {};
  return refine_bracket(*this, outside, inside - outside, 0.0, 1.0, tol, max_iterations, false);
}

SurfaceCrossing Metaball::crossing_newton(const Vec3& outside, const Vec3& inside, double tol,
                                          int max_iterations) const {
  if (!(value(outside) < 1.0 && value(inside) > 1.0)) return {};
  return refine_bracket(*this, outside, inside - outside, 0.0, 1.0, tol, max_iterations, true);
}

SurfaceCrossing Metaball::first_crossing(const Vec3& a, const Vec3& b, int samples, double tol,
                                         int max_iterations) const {
  const Vec3 d = b - a;
  const bool start_inside = value(a) > 1.0;
  samples = std::max(samples, 1);
  double t_prev = 0.0;
  for (int j = 1; j <= samples; ++j) {
    const double t = static_cast<double>(j) / samples;
    const bool now_inside = value(a + t * d) > 1.0;
    if (now_inside != start_inside) {
      const double t_out = start_inside ? t : t_prev;
      const double t_in = start_inside ? t_prev : t;
      return refine_bracket(*this, a, d, t_out, t_in, tol, max_iterations, true);
    }
    t_prev = t;
  }
  return {};
}

SurfaceProjection Metaball::project_to_surface(const Vec3& start, double tol, int max_iterations,
                                               double max_step) const {
  if (max_step <= 0.0) max_step = 0.25 * bound_radius_;
  SurfaceProjection out;
  Vec3 x = start;
  for (int it = 0; it <= max_iterations; ++it) {
    const ValueGradient vg = value_gradient(x);
    out.point = x;
    out.value = vg.value;
    out.gradient = vg.gradient;
    out.iterations = it;
    if (std::abs(vg.value - 1.0) < tol) {
      out.converged = true;
      return out;
    }
    const double g2 = vg.gradient.squaredNorm();
    if (!(g2 > 0.0) || it == max_iterations) break;
    Vec3 step = (1.0 - vg.value) / g2 * vg.gradient;  // Newton step along ∇f
    const double len = step.norm();
    if (len > max_step) step *= max_step / len;
    x += step;
  }
  return out;
}

Metaball Metaball::scaled(double s) const {
  std::vector<Vec3> c = centres();
  std::vector<double> w = weights();
  for (auto& p : c) p *= s;
  for (auto& k : w) k *= s * s;
  return Metaball(c, w);
}

Metaball Metaball::transformed(const Pose& p) const {
  std::vector<Vec3> c = centres();
  for (auto& x : c) x = p.to_world(x);
  return Metaball(c, weights());
}

double value_world(const Metaball& shape, const Pose& pose, const Vec3& world_point) {
  return shape.value(pose.to_body(world_point));
}

ValueGradient value_gradient_world(const Metaball& shape, const Pose& pose,
                                   const Vec3& world_point) {
  ValueGradient vg = shape.value_gradient(pose.to_body(world_point));
  vg.gradient = pose.direction_to_world(vg.gradient);
  return vg;
}

Aabb aabb_world(const Metaball& shape, const Pose& pose) {
  const Vec3 c = pose.to_world(shape.bounding_centre());
  const Vec3 r = Vec3::Constant(shape.bounding_radius());
  return {c - r, c + r};
}

}  // namespace rwmi
