#include "pipelines/stability/driven_sphere_stability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/common/error.hpp"
#include "solver/common/timer.hpp"
#include "solver/coupling/coupled_sphere.hpp"
#include "solver/scene/body_velocity_estimate.hpp"

namespace rwmi::stability {
namespace {

// The periodic 6R x 4R x 4R box in lattice units (dx = dt = rho0 = 1) at tau.
lbm::LbmConfig box_config(const DrivenSphereCase& c, double radius) {
  lbm::LbmConfig config;
  const int nx = static_cast<int>(std::ceil(6 * radius)),
            ny = static_cast<int>(std::ceil(4 * radius));
  config.cells = {nx, ny, ny};
  config.units = Units{1.0, 1.0, 1.0};
  config.viscosity = lattice_viscosity(c.tau);
  config.collision = c.collision;
  return config;  // the scene's guard: numerics.mach_limit's default
}

// The quasi-steady drag 1/2 rho u^2 pi R^2 C_d(Re) of an isolated sphere, lattice units.
double quasi_steady_drag(double u, double radius, double tau) {
  const double re = particle_reynolds(u, radius, tau);
  return 0.5 * u * u * M_PI * radius * radius * scene::schiller_naumann_drag(re);
}

}  // namespace

double lattice_viscosity(double tau) {
  return (tau - 0.5) / 3.0;
}

double particle_reynolds(double u, double radius, double tau) {
  return u * 2.0 * radius / lattice_viscosity(tau);
}

DriveOutcome drive_sphere(const DrivenSphereCase& c, double u, const DrivenSphereSettings& s) {
  const lbm::LbmConfig config = box_config(c, s.radius);
  coupling::SphereMotion motion;
  motion.centre = Vec3(0.5 * config.cells[0], 0.5 * config.cells[1], 0.5 * config.cells[2]) +
                  Vec3(0.1, 0.2, 0.3);  // off the lattice
  motion.velocity = Vec3(u, 0, 0);
  motion.translates = true;
  coupling::CoupledSphere sphere(config, s.radius, motion, c.rule);
  // The drag is averaged over the second half of the first crossing of `distance` cells:
  // later the periodic box's fluid, entrained by the sphere, moves with it and the drag decays.
  const long crossing = static_cast<long>(std::ceil(s.distance / u));
  const long steps = std::max(s.min_steps, crossing);
  DriveOutcome out;
  double late_drag = 0.0;
  try {
    for (out.steps = 0; out.steps < steps; ++out.steps) {
      sphere.step();
      const double drag = -sphere.force().x();  // the sphere moves along +x
      if (!std::isfinite(drag)) {
        out.stable = false;
        out.reason = "drag not finite at step " + std::to_string(out.steps);
        return out;
      }
      if (2 * out.steps >= crossing && out.steps < crossing) late_drag += drag;
    }
  } catch (const NumericalError& e) {
    out.stable = false;
    out.reason = "lattice guard at step " + std::to_string(e.step());
    return out;
  }
  const long late_steps = crossing - (crossing + 1) / 2;
  out.drag_ratio = late_drag / late_steps / quasi_steady_drag(u, s.radius, c.tau);
  if (!(std::abs(out.drag_ratio) <= kDragBand)) {
    out.stable = false;
    out.reason = "drag ratio " + format_printf("%.3g", out.drag_ratio) + " outside +-" +
                 format_printf("%.3g", kDragBand);
  }
  return out;
}

StabilityEntry largest_stable_velocity(const DrivenSphereCase& c, const DrivenSphereSettings& s) {
  Stopwatch clock;
  StabilityEntry e;
  e.c = c;
  auto probe = [&](double u) {
    ++e.runs;
    return drive_sphere(c, u, s);
  };
  const DriveOutcome top = probe(s.u_high);
  if (top.stable) {
    e.max_stable_u = e.first_unstable_u = s.u_high;
    e.drag_ratio = top.drag_ratio;
    e.note = "stable at the bracket's top";
    e.wall_s = clock.seconds();
    return e;
  }
  double lo = s.u_low, hi = s.u_high;
  e.failure = top.reason;
  DriveOutcome at_lo;
  bool lo_tested = false;
  while (hi / lo > 1.0 + s.resolution) {
    const double mid = std::sqrt(lo * hi);
    const DriveOutcome o = probe(mid);
    if (o.stable) {
      lo = mid;
      at_lo = o;
      lo_tested = true;
    } else {
      hi = mid;
      e.failure = o.reason;
    }
  }
  if (!lo_tested) {  // every midpoint failed: is the bracket's bottom stable?
    at_lo = probe(lo);
    if (!at_lo.stable) {
      e.first_unstable_u = lo;
      e.failure = at_lo.reason;
      e.note = "unstable at the bracket's bottom";
      e.wall_s = clock.seconds();
      return e;
    }
  }
  e.max_stable_u = lo;
  e.first_unstable_u = hi;
  e.drag_ratio = at_lo.drag_ratio;
  e.wall_s = clock.seconds();
  return e;
}

}  // namespace rwmi::stability
