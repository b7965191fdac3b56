#include "solver/shape/mass_properties.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"

namespace rwmi {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Gauss–Legendre nodes and weights on [−1, 1] (Newton on P_n from the Chebyshev guess).
void gauss_legendre(int n, std::vector<double>& nodes, std::vector<double>& weights) {
  nodes.assign(n, 0.0);
  weights.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    nodes[i] = x;
    weights[i] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
}

// Radius in (r_out, r_in) bracket (either order) where f(o + r u) = 1, to |f − 1| < 1e-12 or
// a bracket one ulp wide; safeguarded Newton.
double refine_radius(const Metaball& m, const Vec3& o, const Vec3& u, double r_out, double r_in) {
  double r = 0.5 * (r_out + r_in);
  for (int it = 0; it < 100; ++it) {
    const ValueGradient vg = m.value_gradient(o + r * u);
    const double g = vg.value - 1.0;
    if (std::abs(g) < 1e-12) break;
    (g < 0.0 ? r_out : r_in) = r;
    const double lo = std::min(r_out, r_in), hi = std::max(r_out, r_in);
    if (hi - lo <= 1e-15 * hi) break;
    const double slope = vg.gradient.dot(u);
    const double step = slope != 0.0 ? r - g / slope : 0.5 * (lo + hi);
    r = (step > lo && step < hi) ? step : 0.5 * (lo + hi);
  }
  return r;
}

struct RayMoments {
  double m0 = 0.0;  // Σ (r_b³ − r_a³)/3
  double m1 = 0.0;  // Σ (r_b⁴ − r_a⁴)/4
  double m2 = 0.0;  // Σ (r_b⁵ − r_a⁵)/5
};

RayMoments integrate_ray(const Metaball& m, const Vec3& o, const Vec3& u, double r_max,
                         int samples) {
  RayMoments out;
  auto add_interval = [&](double a, double b) {
    out.m0 += (b * b * b - a * a * a) / 3.0;
    out.m1 += (b * b * b * b - a * a * a * a) / 4.0;
    out.m2 += (std::pow(b, 5) - std::pow(a, 5)) / 5.0;
  };
  bool inside = m.value(o) > 1.0;
  double r_prev = 0.0, entry = 0.0;
  for (int j = 1; j <= samples; ++j) {
    const double r = r_max * j / samples;
    const bool now = m.value(o + r * u) > 1.0;
    if (now != inside) {
      const double rc = now ? refine_radius(m, o, u, r_prev, r) : refine_radius(m, o, u, r, r_prev);
      if (now) {
        entry = rc;
      } else {
        add_interval(entry, rc);
      }
      inside = now;
    }
    r_prev = r;
  }
  if (inside) add_interval(entry, r_max);  // cannot happen: r_max bounds the solid
  return out;
}

}  // namespace

double MassProperties::equivalent_radius() const {
  return std::cbrt(3.0 * volume / (4.0 * kPi));
}

MassProperties compute_mass_properties(const Metaball& shape, double density,
                                       const MassIntegrationOptions& options) {
  if (!(density > 0.0 && std::isfinite(density)))
    throw InputError("density", format_number(density), "a finite number > 0");
  std::vector<double> mu, wmu;
  gauss_legendre(options.polar, mu, wmu);
  const int na = options.azimuth;
  const Vec3 o = shape.bounding_centre();
  const double r_max = shape.bounding_radius() * (1.0 + 1e-9);
  const index_t rays = static_cast<index_t>(options.polar) * na;
  std::vector<double> m0(rays), m1x(rays), m1y(rays), m1z(rays);
  std::vector<Mat3> m2(rays);
  for_each_index(rays, [&](index_t n) {
    const int ip = static_cast<int>(n / na), ia = static_cast<int>(n % na);
    const double ct = mu[ip], st = std::sqrt(std::max(0.0, 1.0 - ct * ct));
    const double phi = 2.0 * kPi * (ia + 0.5) / na;
    const Vec3 u(st * std::cos(phi), st * std::sin(phi), ct);
    const RayMoments rm = integrate_ray(shape, o, u, r_max, options.radial_samples);
    const double w = wmu[ip] * 2.0 * kPi / na;
    m0[n] = w * rm.m0;
    m1x[n] = w * rm.m1 * u.x();
    m1y[n] = w * rm.m1 * u.y();
    m1z[n] = w * rm.m1 * u.z();
    m2[n] = w * rm.m2 * (u * u.transpose());
  });
  // Summed serially in ray order: deterministic whatever the thread count.
  double volume = 0.0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
  for (index_t n = 0; n < rays; ++n) {
    volume += m0[n];
    first += Vec3(m1x[n], m1y[n], m1z[n]);
    second += m2[n];
  }
  MassProperties p;
  p.density = density;
  p.volume = volume;
  p.mass = density * volume;
  const Vec3 d = first / volume;  // centroid − o
  p.centroid = o + d;
  const Mat3 central = density * (second - volume * d * d.transpose());  // ∫ρ y yᵀ dV
  p.inertia = central.trace() * Mat3::Identity() - central;
  Eigen::SelfAdjointEigenSolver<Mat3> eig(p.inertia);
  p.principal_moments = eig.eigenvalues();
  p.principal_axes = eig.eigenvectors();
  if (p.principal_axes.determinant() < 0.0) p.principal_axes.col(2) *= -1.0;
  return p;
}

PrincipalShape to_principal_frame(const Metaball& shape, double density,
                                  const MassIntegrationOptions& options) {
  const MassProperties p = compute_mass_properties(shape, density, options);
  PrincipalShape out;
  out.principal_to_input.position = p.centroid;
  out.principal_to_input.orientation = Eigen::Quaterniond(p.principal_axes).normalized();
  out.shape = shape.transformed(out.principal_to_input.inverse());
  out.properties = p;
  out.properties.centroid = Vec3::Zero();
  out.properties.inertia = p.principal_moments.asDiagonal();
  out.properties.principal_axes = Mat3::Identity();
  return out;
}

Metaball scaled_to_equivalent_radius(const Metaball& shape, double radius,
                                     const MassIntegrationOptions& options) {
  if (!(radius > 0.0 && std::isfinite(radius)))
    throw InputError("equivalent_radius", format_number(radius), "a finite number > 0");
  const double r_eq = compute_mass_properties(shape, 1.0, options).equivalent_radius();
  return shape.scaled(radius / r_eq);
}

}  // namespace rwmi
