#include "pipelines/pareto/dem_reference_cases.hpp"

#include <cmath>

#include "solver/dem/contact_shape_metaball.hpp"
#include "solver/shape/metaball.hpp"

namespace rwmi::pareto {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The metaball's core is fitted once per process (the fit costs more than a collision).
const dem::ContactShape& collision_shape(CollisionShape shape) {
  static const dem::ContactShape sphere = dem::make_sphere_contact_shape(0.05);
  if (shape == CollisionShape::kSphere) return sphere;
  // f = k / |x - x1|^2 + k / |x - x2|^2, x1,2 = (-+0.03, 0, 0), k = 9e-4 m^2: semi-axes
  // ~0.062 m along x and 0.03 m across; R_s = 0.01 m.
  static const dem::ContactShape metaball = dem::contact_shape_from_metaball(
      Metaball({Vec3(-0.03, 0, 0), Vec3(0.03, 0, 0)}, {9e-4, 9e-4}), 0.01);
  return metaball;
}

dem::DemConfig collision_config(const BinaryCollisionSpec& spec) {
  dem::DemConfig c;
  c.domain.lo = Vec3::Constant(-1.0);
  c.domain.hi = Vec3::Constant(1.0);
  c.materials[0].density = 1000.0;
  c.materials[0].normal_stiffness = 1e4;
  c.materials[0].restitution = spec.restitution;
  c.materials[0].friction = 0.0;
  c.solver.tolerance = spec.tolerance;
  return c;
}

// The collision direction: the shape file's x axis (the metaball's long axis) in the
// principal frame, which is the world frame of a body at identity orientation.
Vec3 collision_axis(const dem::ContactShape& shape) {
  return (shape.shape_to_principal * Vec3::UnitX()).normalized();
}

// Peak of the parabola through three equally spaced samples y0 <= y1 >= y2.
double parabola_peak(double y0, double y1, double y2) {
  const double curvature = y0 - 2 * y1 + y2;
  return curvature < 0 ? y1 - (y0 - y2) * (y0 - y2) / (8 * curvature) : y1;
}

// The pair's body mass, critical step, damping ratio and undamped contact frequency.
struct PairSetup {
  const dem::ContactShape& shape;
  double mass = 0.0, critical_dt = 0.0, zeta = 0.0, omega0 = 0.0;
};

PairSetup pair_setup(const BinaryCollisionSpec& spec) {
  PairSetup p{collision_shape(spec.shape)};
  const dem::DemConfig config = collision_config(spec);
  dem::DemSystem probe(config, {p.shape});
  probe.add_body(0, 0, Vec3::Zero());
  p.mass = probe.bodies().mass[0];
  p.critical_dt = probe.critical_time_step();
  p.zeta = dem::damping_ratio_from_restitution(spec.restitution);
  p.omega0 = std::sqrt(config.materials[0].normal_stiffness / (0.5 * p.mass));  // m_eff = m/2
  return p;
}

}  // namespace

double binary_contact_duration(const BinaryCollisionSpec& spec) {
  const PairSetup p = pair_setup(spec);
  return kPi / (p.omega0 * std::sqrt(1.0 - p.zeta * p.zeta));
}

BinaryCollisionResult run_binary_collision(const BinaryCollisionSpec& spec) {
  const PairSetup p = pair_setup(spec);
  dem::DemConfig config = collision_config(spec);
  BinaryCollisionResult r;
  r.contact_duration = kPi / (p.omega0 * std::sqrt(1.0 - p.zeta * p.zeta));
  r.max_overlap_reference = spec.approach_speed / p.omega0 *
                            std::exp(-p.zeta * std::acos(p.zeta) / std::sqrt(1 - p.zeta * p.zeta));
  r.dt = spec.dt > 0 ? spec.dt : spec.dt_fraction * p.critical_dt;
  config.dt = r.dt;
  config.safety = 1.0;
  dem::DemSystem dem(config, {p.shape});
  const Vec3 axis = collision_axis(p.shape);
  // Bounding spheres 2 % apart: the bodies meet after a short free flight.
  const double v = 0.5 * spec.approach_speed;
  const double start = 1.02 * p.shape.bounding_radius + spec.phase * v * r.dt;
  dem.add_body(0, 0, -start * axis, dem::Quat::Identity(), v * axis);
  dem.add_body(0, 0, start * axis, dem::Quat::Identity(), -v * axis);
  const long max_steps =
      std::lround((2 * start / spec.approach_speed + 3 * r.contact_duration) / r.dt);
  double y0 = 0, y1 = 0;
  for (; r.steps < max_steps && !r.separated; ++r.steps) {
    dem.step();
    const double y2 = dem.stats().max_overlap_ratio * p.shape.dilation;
    if (dem.stats().contacts > 0) ++r.contact_steps;
    if (y1 >= y0 && y1 >= y2 && y1 > 0)
      r.max_overlap = std::max(r.max_overlap, parabola_peak(y0, y1, y2));
    r.separated = r.contact_steps > 0 && dem.stats().contacts == 0;
    y0 = y1, y1 = y2;
  }
  const auto& b = dem.bodies();
  r.restitution = (b.velocity[1] - b.velocity[0]).dot(axis) / spec.approach_speed;
  return r;
}

}  // namespace rwmi::pareto
