// Binary collision of two bodies (dem_stress.hpp): the step against the critical step.
#include <algorithm>
#include <cmath>

#include "pipelines/stress/dem_stress.hpp"
#include "solver/dem/dem_system.hpp"
#include "solver/dem/placement.hpp"
#include "solver/dem/rigid_body.hpp"

namespace rwmi::stress {
namespace {

dem::DemConfig collision_config(const dem::ContactShape& shape, const CollisionSettings& s) {
  dem::DemConfig c;
  dem::Material m;
  m.normal_stiffness = s.stiffness;
  m.restitution = s.restitution;
  m.friction = 0.0;  // frictionless: the kinetic energy is the only reservoir
  m.rolling_friction = 0.0;
  c.materials = {m};
  const double span = 20.0 * shape.bounding_radius;
  c.domain.lo = Vec3::Constant(-span);
  c.domain.hi = Vec3::Constant(span);
  if (s.contact_tolerance > 0.0) c.solver.tolerance = s.contact_tolerance;
  c.dt = 1.0;  // set from the critical step once the bodies exist
  return c;
}

dem::Quat body_orientation(std::uint64_t seed, std::uint64_t body) {
  return seed == 0 ? dem::Quat::Identity() : dem::random_orientation(seed, body);
}

// Whether the two bodies, at rest at centre distance d along x, touch.
bool touching_at(const dem::ContactShape& shape, const CollisionSettings& s, double d) {
  dem::DemSystem probe(collision_config(shape, s), {shape});
  probe.add_body(0, 0, Vec3(-0.5 * d, 0, 0), body_orientation(s.orientation_seed, 0));
  probe.add_body(0, 0, Vec3(0.5 * d, 0, 0), body_orientation(s.orientation_seed, 1));
  probe.compute_forces();
  return probe.stats().contacts > 0;
}

// The centre distance at which the dilated surfaces first touch (bisection to 1e-6 R_b).
double touch_distance(const dem::ContactShape& shape, const CollisionSettings& s) {
  double lo = 0.0, hi = 2.0 * shape.bounding_radius;  // touching at lo, apart at hi
  while (hi - lo > 1e-6 * shape.bounding_radius) {
    const double mid = 0.5 * (lo + hi);
    (touching_at(shape, s, mid) ? lo : hi) = mid;
  }
  return hi;
}

double relative_normal_speed(const dem::RigidBodies& b) {
  return b.velocity[1].x() - b.velocity[0].x();  // < 0: approaching
}

}  // namespace

CollisionResult run_collision(const dem::ContactShape& shape, const CollisionSettings& s) {
  const double d_touch = touch_distance(shape, s);
  dem::DemSystem sys(collision_config(shape, s), {shape});
  const Vec3 v(0.5 * s.impact_speed, 0, 0);
  sys.add_body(0, 0, Vec3::Zero(), body_orientation(s.orientation_seed, 0), v);
  sys.add_body(0, 0, Vec3::Zero(), body_orientation(s.orientation_seed, 1), -v);
  CollisionResult r;
  r.critical_dt = sys.critical_time_step();
  r.dt = s.ratio * r.critical_dt;
  sys.config().dt = r.dt;
  // Three steps of approach before the surfaces meet.
  const double start = d_touch + 3.0 * s.impact_speed * r.dt;
  sys.bodies().position[0] = Vec3(-0.5 * start, 0, 0);
  sys.bodies().position[1] = Vec3(0.5 * start, 0, 0);
  const double e0 = sys.total_energy(), u0 = relative_normal_speed(sys.bodies());
  const double mass = sys.bodies().mass[0];
  const double contact_time = M_PI * std::sqrt(0.5 * mass / s.stiffness);
  const long budget = 100 + static_cast<long>(40.0 * contact_time / r.dt);
  bool was_in_contact = false;
  for (long n = 0; n < budget; ++n) {
    sys.step();
    const dem::ContactStats& st = sys.stats();
    const double e = sys.total_energy();
    if (!std::isfinite(e) || st.failed > 0 || e > 1e3 * e0) {
      r.blew_up = true;
      break;
    }
    r.max_overlap_ratio = std::max(r.max_overlap_ratio, st.max_overlap_ratio);
    if (st.contacts > 0) {
      was_in_contact = true;
      ++r.steps_in_contact;
    } else if (was_in_contact) {
      r.separated = true;
      break;
    }
  }
  r.energy_ratio = sys.total_energy() / e0;
  r.restitution = -relative_normal_speed(sys.bodies()) / u0;
  if (r.blew_up) r.energy_ratio = std::max(r.energy_ratio, 1e3);
  return r;
}

}  // namespace rwmi::stress
