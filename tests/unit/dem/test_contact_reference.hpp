#pragma once
// Brute-force reference for sphero-metaball contacts: dense sampling of both core surfaces
// (rays from every control point, first crossing of f = 1 by marching and bisection), the
// closest sample pairs, then two finer samplings of each candidate's neighbourhoods (see
// brute_force). With n directions the angular spacing is h ~ sqrt(4 pi / n); after refinement
// the distance error is ~ (h/4096)^2 R, far below 1e-3 R.
#include <Eigen/Geometry>
#include <algorithm>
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
  std::vector<Vec3> world{};
  void update() {
    world.resize(shape.size());
    pose_core_points(shape, position, orientation.toRotationMatrix(), world.data());
  }
  CoreView view() const {
    return core_view(shape, world.data(), position, orientation.toRotationMatrix());
  }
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

// First crossing of f = 1 along origin + t u from t0 (inside: f >= 1) up to reach, marching in
// reach/160 and bisecting (60 halvings).
inline bool ray_exit(const CoreView& c, const Vec3& origin, const Vec3& u, double t0, double reach,
                     Vec3& out) {
  const double step = reach / 160.0;
  for (double t = t0; t < reach; t += step) {
    if (core_value(c, origin + (t + step) * u) >= 1.0) continue;
    double lo = t, hi = t + step;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (core_value(c, origin + mid * u) >= 1.0 ? lo : hi) = mid;
    }
    out = origin + 0.5 * (lo + hi) * u;
    return true;
  }
  return false;
}

// Surface samples seen from every control point (each lies inside its core): first exits of
// rays in `dirs` from each x_i. Unlike rays from one centre this reaches the surface of
// non-star-shaped cores (waists, ears) too.
struct RaySamples {
  std::vector<Vec3> points, origins, directions;
  std::vector<double> start;  // t0 of each ray (the control point's inner radius)
};

inline RaySamples sample_from_control_points(const CoreView& c, double reach, int rays) {
  RaySamples s;
  for (int i = 0; i < c.count; ++i)
    for (int k = 0; k < rays; ++k) {
      const Vec3 u = fibonacci_direction(k, rays);
      Vec3 p;
      if (!ray_exit(c, c.points[i], u, c.inner_radius[i], reach, p)) continue;
      s.points.push_back(p);
      s.origins.push_back(c.points[i]);
      s.directions.push_back(u);
      s.start.push_back(c.inner_radius[i]);
    }
  return s;
}

// Refines sample k of s: a 33 x 33 cone of rays of half-angle `half` about its ray.
inline RaySamples refine(const CoreView& c, const RaySamples& s, int k, double half, double reach) {
  RaySamples out;
  for (const Vec3& u : cone_directions(s.directions[k], half, 33)) {
    Vec3 p;
    if (!ray_exit(c, s.origins[k], u, s.start[k], reach, p)) continue;
    out.points.push_back(p);
    out.origins.push_back(s.origins[k]);
    out.directions.push_back(u);
    out.start.push_back(s.start[k]);
  }
  return out;
}

inline void closest_pair(const RaySamples& s0, const RaySamples& s1, int& i0, int& i1, double& d2) {
  Sampled a{s0.points, s0.directions}, b{s1.points, s1.directions};
  closest_pair(a, b, i0, i1, d2);
}

// Coarse: `directions` rays in total per core (spread over its control points, at least 120
// each); the closest sample pair of each sample of core 0, up to 6 candidates whose ends are
// 0.2 apart; each refined twice (cones of 2 h and h/4, h the angular spacing, 33 x 33 rays:
// spacing h/64, distance error ~ R (h/64)^2 < 1e-5 R); the smallest wins and is refined twice
// more (h/32, h/256: final spacing h/4096, distance error < 1e-8 R).
inline Reference brute_force(const CoreView& c0, double reach0, const CoreView& c1, double reach1,
                             int directions = 3000) {
  Reference r;
  const int rays0 = std::max(120, directions / c0.count),
            rays1 = std::max(120, directions / c1.count);
  const RaySamples s0 = sample_from_control_points(c0, reach0, rays0);
  const RaySamples s1 = sample_from_control_points(c1, reach1, rays1);
  for (const Vec3& p : s1.points)
    if (core_value(c0, p) >= 1.0) r.intersecting = true;
  for (const Vec3& p : s0.points)
    if (core_value(c1, p) >= 1.0) r.intersecting = true;
  // Each sample of core 0 with its closest sample of core 1.
  struct Candidate {
    double d2;
    int p, q;
  };
  std::vector<Candidate> all;
  for (std::size_t p = 0; p < s0.points.size(); ++p) {
    Candidate best{std::numeric_limits<double>::infinity(), static_cast<int>(p), 0};
    for (std::size_t q = 0; q < s1.points.size(); ++q) {
      const double d2 = (s0.points[p] - s1.points[q]).squaredNorm();
      if (d2 < best.d2) best = {d2, static_cast<int>(p), static_cast<int>(q)};
    }
    all.push_back(best);
  }
  std::sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) {
    return a.d2 < b.d2 || (a.d2 == b.d2 && a.p < b.p);
  });
  std::vector<Candidate> chosen;
  for (const Candidate& c : all) {
    if (chosen.size() >= 6) break;
    bool distinct = true;
    for (const Candidate& k : chosen)
      distinct = distinct && ((s0.points[c.p] - s0.points[k.p]).norm() > 0.2 ||
                              (s1.points[c.q] - s1.points[k.q]).norm() > 0.2);
    if (distinct) chosen.push_back(c);
  }
  const double h0 = std::sqrt(4.0 * M_PI / rays0), h1 = std::sqrt(4.0 * M_PI / rays1);
  double best_d2 = std::numeric_limits<double>::infinity();
  Vec3 best_point = Vec3::Zero();
  RaySamples best_a, best_b;
  int best_i0 = 0, best_i1 = 0;
  for (const Candidate& cand : chosen) {
    RaySamples a = s0, b = s1;
    int i0 = cand.p, i1 = cand.q;
    double d2 = cand.d2;
    for (int level = 0; level < 2; ++level) {  // two refinements, each ~8x finer
      const double f = level == 0 ? 2.0 : 0.25;
      RaySamples ra = refine(c0, a, i0, f * h0, reach0), rb = refine(c1, b, i1, f * h1, reach1);
      if (ra.points.empty() || rb.points.empty()) break;
      a = std::move(ra);
      b = std::move(rb);
      closest_pair(a, b, i0, i1, d2);
    }
    if (d2 < best_d2) {
      best_d2 = d2;
      best_a = std::move(a);
      best_b = std::move(b);
      best_i0 = i0;
      best_i1 = i1;
    }
  }
  // Two more refinements of the winner (h/32, h/256): where the distance is nearly flat
  // (conforming surfaces) the normal at the closest samples converges slowly.
  for (const double f : {1.0 / 32.0, 1.0 / 256.0}) {
    if (best_a.points.empty() || best_b.points.empty()) break;
    RaySamples ra = refine(c0, best_a, best_i0, f * h0, reach0),
               rb = refine(c1, best_b, best_i1, f * h1, reach1);
    if (ra.points.empty() || rb.points.empty()) break;
    best_a = std::move(ra);
    best_b = std::move(rb);
    closest_pair(best_a, best_b, best_i0, best_i1, best_d2);
  }
  if (!best_a.points.empty()) best_point = best_a.points[best_i0];
  r.core_distance = std::sqrt(best_d2);
  double f;
  Vec3 g;
  core_value_gradient(c0, best_point, f, g);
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
