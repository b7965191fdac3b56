// The two-body gap walk of walk_stress.hpp.
#include <algorithm>
#include <cmath>
#include <vector>

#include "pipelines/stress/dem_stress.hpp"
#include "pipelines/stress/walk_stress.hpp"
#include "solver/common/parallel.hpp"
#include "solver/common/rng.hpp"
#include "solver/coupling/solute_particle.hpp"
#include "solver/rwm/random_walk.hpp"
#include "solver/shape/mass_properties.hpp"
#include "solver/shape/shape_file.hpp"

namespace rwmi::stress {
namespace {

constexpr double kRadius = 1e-3;     // R_eq [m]
constexpr double kDiffusion = 1e-9;  // D [m^2/s]

// The shape at R_eq with its centroid at the origin.
Metaball centred_shape(const std::string& name) {
  if (name == "sphere") return Metaball({Vec3::Zero()}, {kRadius * kRadius});
  const Metaball m = scaled_to_equivalent_radius(
      read_shape_file((stress_particles_dir() / (name + ".json")).string()).shape, kRadius);
  Pose shift;
  shift.position = -compute_mass_properties(m).centroid;
  return m.transformed(shift);
}

// The largest (sign +1) or smallest (-1) x of the surface, on a 25 x 25 grid of x-rays.
double surface_extent_x(const Metaball& m, double sign) {
  const Vec3 c = m.bounding_centre();
  const double r = m.bounding_radius();
  double best = -1e300;
  for (int j = 0; j < 25; ++j)
    for (int k = 0; k < 25; ++k) {
      const double y = c.y() - r + 2.0 * r * j / 24.0, z = c.z() - r + 2.0 * r * k / 24.0;
      const Vec3 a(c.x() + sign * 1.01 * r, y, z), b(c.x() - sign * 1.01 * r, y, z);
      const SurfaceCrossing x = m.first_crossing(a, b, 64, 1e-9);
      if (x.found) best = std::max(best, sign * x.point.x());
    }
  return sign * best;
}

struct GapGeometry {
  std::vector<Metaball> shapes;
  coupling::BodyPoses poses;
  SoluteDomain domain;
  double surface0 = 0.0, surface1 = 0.0;  // x of the two facing surfaces on the axis
  double centre0 = 0.0, centre1 = 0.0;
};

GapGeometry gap_geometry(const GapSettings& s) {
  GapGeometry g;
  g.shapes = {centred_shape(s.shape)};
  const Metaball& m = g.shapes[0];
  const double gap = s.gap * kRadius;
  const double right = surface_extent_x(m, 1.0), left = surface_extent_x(m, -1.0);
  g.centre0 = -0.5 * gap - right;
  g.centre1 = 0.5 * gap - left;
  g.surface0 = -0.5 * gap;
  g.surface1 = 0.5 * gap;
  for (double x : {g.centre0, g.centre1}) {
    Pose p;
    p.position = Vec3(x, 0, 0);
    g.poses.pose.push_back(p);
    g.poses.shape.push_back(0);
  }
  const double rb = m.bounding_radius() + 0.5 * kRadius;
  const Vec3 half(rb, rb, rb);
  g.domain = make_box_domain(Vec3(g.centre0, 0, 0) + m.bounding_centre() - half,
                             Vec3(g.centre1, 0, 0) + m.bounding_centre() + half,
                             FaceBoundary::kReflecting);
  return g;
}

// Uniform in the fluid of the box: rejection with the counter RNG keyed by (seed, id, attempt).
Vec3 uniform_fluid_point(const GapGeometry& g, const coupling::SoluteBodyInteraction& bodies,
                         std::uint64_t seed, std::uint64_t id) {
  for (std::uint64_t attempt = 0;; ++attempt) {
    const auto w = philox_words(seed, id, attempt);
    Vec3 x;
    for (int a = 0; a < 3; ++a)
      x[a] = g.domain.lo[a] + unit_closed_open(w[a]) * (g.domain.hi[a] - g.domain.lo[a]);
    if (!bodies.inside_any(x, g.poses)) return x;
  }
}

// Occupancy bins: 8 x 4 x 4 over [centre0, centre1] x [-R, R]^2, then one bin for the rest.
constexpr int kBinsX = 8, kBinsYZ = 4;
constexpr long kReferenceFactor = 8;  // the reference sample is this many times larger
int bin_of(const GapGeometry& g, const Vec3& x) {
  const double u = (x.x() - g.centre0) / (g.centre1 - g.centre0);
  const double v = (x.y() + kRadius) / (2.0 * kRadius), w = (x.z() + kRadius) / (2.0 * kRadius);
  if (u < 0 || u >= 1 || v < 0 || v >= 1 || w < 0 || w >= 1) return kBinsX * kBinsYZ * kBinsYZ;
  return static_cast<int>(u * kBinsX) +
         kBinsX * (static_cast<int>(v * kBinsYZ) + kBinsYZ * static_cast<int>(w * kBinsYZ));
}

bool in_gap(const GapGeometry& g, const Vec3& x) {
  return x.x() >= g.surface0 && x.x() <= g.surface1 && std::abs(x.y()) < kRadius &&
         std::abs(x.z()) < kRadius;
}

struct Occupancy {
  std::vector<double> bins = std::vector<double>(kBinsX * kBinsYZ * kBinsYZ + 1, 0.0);
  double gap = 0.0, total = 0.0;
  void add(const GapGeometry& g, const Vec3& x) {
    bins[bin_of(g, x)] += 1.0;
    gap += in_gap(g, x);
    total += 1.0;
  }
};

// Two-sample chi^2 of homogeneity; bins with fewer than 5 expected in either sample are merged
// into the last (outer) bin.
void chi2_two_sample(const Occupancy& a, const Occupancy& b, GapResult& r) {
  std::vector<double> na = a.bins, nb = b.bins;
  const std::size_t outer = na.size() - 1;
  const double fa = a.total / (a.total + b.total), fb = 1.0 - fa;
  for (std::size_t i = 0; i < outer; ++i)
    if ((na[i] + nb[i]) * std::min(fa, fb) < 5.0) {
      na[outer] += na[i];
      nb[outer] += nb[i];
      na[i] = nb[i] = 0.0;
    }
  r.chi2 = 0.0;
  r.dof = -1;
  for (std::size_t i = 0; i < na.size(); ++i) {
    const double pooled = na[i] + nb[i];
    if (pooled <= 0.0) continue;
    const double ea = pooled * fa, eb = pooled * fb;
    r.chi2 += (na[i] - ea) * (na[i] - ea) / ea + (nb[i] - eb) * (nb[i] - eb) / eb;
    ++r.dof;
  }
  r.chi2_critical = chi2_quantile(std::max(r.dof, 1), 3.09);
  r.gap_bias = (a.gap / a.total) / (b.gap / b.total) - 1.0;
  r.gap_bias_sigma = std::sqrt(1.0 / std::max(a.gap, 1.0) + 1.0 / std::max(b.gap, 1.0));
}

std::uint64_t count_inside(const SoluteParticles& p, const coupling::SoluteBodyInteraction& in,
                           const GapGeometry& g) {
  const auto n = static_cast<index_t>(p.size());
  return static_cast<std::uint64_t>(
      parallel_sum<index_t>(n, [&](index_t i) { return in.inside_any(p.position(i), g.poses); }));
}

}  // namespace

double chi2_quantile(int dof, double z) {
  const double k = dof, c = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - c + z * std::sqrt(c), 3);
}

GapResult run_gap_walk(const GapSettings& s) {
  const GapGeometry g = gap_geometry(s);
  GapResult r;
  r.settings = s;
  const double sigma = s.step_ratio * s.gap * kRadius;
  r.step_over_radius = sigma / kRadius;
  // Enough steps to travel R_eq (rms): the occupancy of the bins relaxes to what the walk
  // keeps stationary.
  r.steps = std::clamp(static_cast<int>(std::ceil(1.0 / (r.step_over_radius * r.step_over_radius))),
                       10, std::max(10, s.max_steps));
  RandomWalkParams walk;
  walk.diffusion = kDiffusion;
  walk.dt = sigma * sigma / (2.0 * kDiffusion);
  walk.seed = s.seed;
  coupling::SoluteBodyParams params;
  params.diffusion = walk.diffusion;
  params.dt = walk.dt;
  params.seed = walk.seed;
  const coupling::SoluteBodyInteraction bodies(g.shapes, g.domain, params);
  SoluteParticles particles;
  SoluteLedger ledger;
  particles.reserve(static_cast<std::size_t>(s.particles));
  for (long i = 0; i < s.particles; ++i)
    particles.push_back(uniform_fluid_point(g, bodies, s.seed + 1, i), i);
  ledger.record_injected(particles.size());
  particles.track_previous(true);
  bodies.remove_inside(particles, g.poses, ledger);
  coupling::SoluteBodyStats stats;
  for (int step = 0; step < r.steps; ++step) {
    random_walk_step(particles, ZeroFlow{}, g.domain, walk, step, ledger);
    stats.add(bodies.apply(particles, g.poses, g.poses, step, ledger));
    r.ledger_exact = r.ledger_exact && ledger.matches(particles.size()) &&
                     ledger.injected == static_cast<std::uint64_t>(s.particles);
    r.inside_max = std::max(r.inside_max, count_inside(particles, bodies, g));
  }
  const double particle_steps = static_cast<double>(s.particles) * r.steps;
  r.reflected_per_step = stats.outside_inside / particle_steps;
  r.returned_per_step = stats.returned_to_start / particle_steps;
  Occupancy walked, reference;
  for (std::size_t i = 0; i < particles.size(); ++i) walked.add(g, particles.position(i));
  for (long i = 0; i < kReferenceFactor * s.particles; ++i)
    reference.add(g, uniform_fluid_point(g, bodies, s.seed + 2, i));
  chi2_two_sample(walked, reference, r);
  return r;
}

}  // namespace rwmi::stress
