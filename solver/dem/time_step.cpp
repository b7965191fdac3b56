#include "solver/dem/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/common/error.hpp"

namespace rwmi::dem {

double critical_time_step(double mass, double min_inertia, double lever, double stiffness) {
  const double omega2 = stiffness * (2.0 / mass + 2.0 * lever * lever / min_inertia);
  return 2.0 / std::sqrt(omega2);
}

double damped_step_factor(double zeta) {
  return std::sqrt(1.0 + zeta * zeta) - zeta;
}

double critical_time_step(const RigidBodies& b, const std::vector<ContactShape>& shapes,
                          const std::vector<Material>& materials) {
  double k = 0.0, factor = 1.0;
  for (const Material& m : materials) {
    k = std::max(k, m.normal_stiffness * std::max(1.0, m.tangential_stiffness_ratio));
    // A pair's damping ratio comes from the mean restitution of its two materials, so the most
    // damped single material bounds every pair's.
    factor = std::min(factor, damped_step_factor(damping_ratio_from_restitution(m.restitution)));
  }
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.prescribed_motion(i)) continue;
    const double lever = shapes[b.shape[i]].bounding_radius;
    dt = std::min(dt, critical_time_step(b.mass[i], b.inertia[i].minCoeff(), lever, k));
  }
  return factor * dt;
}

int dem_sub_steps(double fluid_dt, double dem_dt) {
  if (!(dem_dt > 0.0) || !(fluid_dt > 0.0))
    throw InputError("numerics.dem_dt", format_number(dem_dt), "> 0 s");
  const double ratio = fluid_dt / dem_dt;
  const double n = std::round(ratio);
  if (!(n <= kMaxDemSubSteps))
    throw InputError("numerics.dem_dt", format_number(dem_dt),
                     "at least numerics.dt / " + format_number(kMaxDemSubSteps) + " = " +
                         format_number(fluid_dt / kMaxDemSubSteps) + " s (at most " +
                         format_number(kMaxDemSubSteps) + " DEM sub-steps per step; now " +
                         format_number(ratio) + ")");
  if (n < 1.0 || std::abs(ratio - n) > 1e-6 * ratio)
    throw InputError("numerics.dem_dt", format_number(dem_dt),
                     "fluid step / an integer (fluid step " + format_number(fluid_dt) + " s)");
  return static_cast<int>(n);
}

}  // namespace rwmi::dem
