#pragma once
// Brute-force reference for sphero-metaball contacts: dense sampling of both core surfaces
// (rays from the core centre, outermost crossing by bisection), the closest sample pair, then a
// second, 8x finer sampling of the two neighbourhoods. With n directions the angular spacing
// is h ~ sqrt(4 pi / n); after refinement the distance error is ~ (h/16)^2 R, far below 1e-3 R.
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "solver/dem/contact_geometry.hpp"
#include "solver/dem/rigid_body.hpp"

namespace rwmi::dem::reference {

struct PosedCore {
  ContactShape shape;
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();
  std::vector<Vec3> world;
  void update() {
    world.resize(shape.size());
    pose_core_points(shape, position, orientation.toRotationMatrix(), world.data());
  }
  CoreView view() const { return core_view(shape, world.data()); }
};

inline Vec3 fibonacci_direction(int k, int n) {
  const double z = 1.0 - (2.0 * k + 1.0) / n;
  const double phi = k * M_PI * (3.0 - std::sqrt(5.0));
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  return Vec3(s * std::cos(phi), s * std::sin(phi), z);
}

// Outermost crossing of f = 1 along centre + t u, t from reach down to 0.
inline bool ray_surface(const CoreView& c, const Vec3& centre, const Vec3& u, double reach,
                        Vec3& out) {
  const int steps = 80;  // cores are compact: a crossing is never thinner than reach / 80
  double t_out = reach;
  for (int s = 1; s <= steps; ++s) {
    const double t = reach * (1.0 - static_cast<double>(s) / steps);
    if (core_value(c, centre + t * u) >= 1.0) {
      double lo = t, hi = t_out;  // f(lo) >= 1 > f(hi)
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (core_value(c, centre + mid * u) >= 1.0 ? lo : hi) = mid;
      }
      out = centre + 0.5 * (lo + hi) * u;
      return true;
    }
    t_out = t;
  }
  return false;
}

struct Sampled {
  std::vector<Vec3> points;
  std::vector<Vec3> directions;
};

inline Sampled sample_directions(const CoreView& c, const Vec3& centre, double reach,
                                 const std::vector<Vec3>& dirs) {
  Sampled s;
  for (const Vec3& u : dirs) {
    Vec3 p;
    if (ray_surface(c, centre, u, reach, p)) {
      s.points.push_back(p);
      s.directions.push_back(u);
    }
  }
  return s;
}

inline std::vector<Vec3> cone_directions(const Vec3& axis, double half_angle, int n) {
  Vec3 e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  std::vector<Vec3> d;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double a = half_angle * (2.0 * i / (n - 1) - 1.0);
      const double b = half_angle * (2.0 * j / (n - 1) - 1.0);
      d.push_back((axis + a * e1 + b * e2).normalized());
    }
  return d;
}

inline void closest_pair(const Sampled& s0, const Sampled& s1, int& i0, int& i1, double& d2) {
  d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s0.points.size(); ++i)
    for (std::size_t j = 0; j < s1.points.size(); ++j) {
      const double d = (s0.points[i] - s1.points[j]).squaredNorm();
      if (d < d2) {
        d2 = d;
        i0 = static_cast<int>(i);
        i1 = static_cast<int>(j);
      }
    }
}

struct Reference {
  double core_distance = 0.0;   // > 0: cores apart
  Vec3 normal = Vec3::UnitX();  // outward normal of core 0 at its closest point
  bool intersecting = false;
};

inline Vec3 core_centre(const CoreView& c) {
  Vec3 m = Vec3::Zero();
  for (int i = 0; i < c.count; ++i) m += c.points[i];
  return m / c.count;
}

inline Reference brute_force(const CoreView& c0, double reach0, const CoreView& c1, double reach1,
                             int directions = 3000) {
  Reference r;
  const Vec3 m0 = core_centre(c0), m1 = core_centre(c1);
  std::vector<Vec3> dirs;
  for (int k = 0; k < directions; ++k) dirs.push_back(fibonacci_direction(k, directions));
  Sampled s0 = sample_directions(c0, m0, reach0, dirs);
  Sampled s1 = sample_directions(c1, m1, reach1, dirs);
  for (const Vec3& p : s1.points)
    if (core_value(c0, p) >= 1.0) r.intersecting = true;
  int i0 = 0, i1 = 0;
  double d2;
  closest_pair(s0, s1, i0, i1, d2);
  const double h = std::sqrt(4.0 * M_PI / directions);
  for (int level = 0; level < 2; ++level) {  // two refinements, each ~8x finer
    const double half = (level == 0 ? 2.0 : 0.25) * h;
    s0 = sample_directions(c0, m0, reach0, cone_directions(s0.directions[i0], half, 33));
    s1 = sample_directions(c1, m1, reach1, cone_directions(s1.directions[i1], half, 33));
    closest_pair(s0, s1, i0, i1, d2);
  }
  r.core_distance = std::sqrt(d2);
  double f;
  Vec3 g;
  core_value_gradient(c0, s0.points[i0], f, g);
  r.normal = -g.normalized();
  return r;
}

// A random connected core of 2-4 points (each point's own ball B(x_i, sqrt k_i) overlaps the
// first point's, so the solid is one piece) with dilation R_s.
inline ContactShape random_core(std::mt19937& rng, double dilation) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), w(0.3, 0.45);
  std::uniform_int_distribution<int> count(2, 4);
  ContactShape s;
  const int n = count(rng);
  Vec3 mean = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3 p = i == 0 ? Vec3::Zero() : Vec3(0.35 * Vec3(u(rng), u(rng), u(rng)));
    const double r = w(rng);
    s.points.push_back(p);
    s.weights.push_back(r * r / n);  // n points of weight r^2/n: the union-ball radius stays ~r
    mean += p;
  }
  for (Vec3& p : s.points) p -= mean / n;
  s.dilation = dilation;
  finish_contact_shape(s);
  return s;
}

inline Quat random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  return Quat(g(rng), g(rng), g(rng), g(rng)).normalized();
}

}  // namespace rwmi::dem::reference
