#pragma once
// DEM time step: stability estimate and sub-stepping inside a fluid step.
//
// A linear contact of stiffness k between two bodies of mass m and smallest principal moment I,
// with lever arm r (the bounding radius), has the highest angular frequency
//   omega^2 = k (2/m + 2 r^2 / I)  (translation plus rotation of both bodies),
// and velocity Verlet is stable for dt < 2/omega. With the dashpot (damping ratio zeta from the
// restitution, contact_law.hpp) the explicit scheme's bound shrinks to
//   dt_crit = (2/omega) (sqrt(1 + zeta^2) - zeta)
// (central differences with viscous damping; e = 0.5: x 0.81, e = 0.3: x 0.70), taken for the
// most damped material. Without that factor a resting pack of damped spheres (e = 0.3) gained
// energy from dt = 0.9 x the undamped estimate (issue 15, docs/stress.md). The allowed step
// is safety * critical (numerics.dem_safety, default kDefaultDemSafety).
#include <vector>

#include "solver/dem/contact_law.hpp"
#include "solver/dem/contact_shape.hpp"
#include "solver/dem/rigid_body.hpp"

namespace rwmi::dem {

// The default numerics.dem_safety: the fastest swept dt / dt_crit whose worst measured
// binary-collision error stays within 5 % (`rwmi study pareto`, docs/accuracy.md: restitution
// 4.9 % over e = 0.2-0.8, overlap 3.4 %; 6.6 % and 8.8 % at 0.2; `rwmi study stress`: 2.9 % at
// e = 0.5 over k_n 1e3-1e6 N/m). Within 1 % needs 0.03 (rwmi check prints a note).
inline constexpr double kDefaultDemSafety = 0.1;

// Critical step over all bodies, the stiffest and the most damped material (inf when there are
// no bodies).
double critical_time_step(const RigidBodies& bodies, const std::vector<ContactShape>& shapes,
                          const std::vector<Material>& materials);
// Undamped critical step for one body type: mass m, smallest moment I, lever r, stiffness k.
double critical_time_step(double mass, double min_inertia, double lever, double stiffness);
// The factor sqrt(1 + zeta^2) - zeta in (0, 1] by which damping ratio zeta >= 0 shortens it.
double damped_step_factor(double zeta);

// Number of DEM sub-steps per fluid step; throws rwmi::InputError("numerics.dem_dt") unless
// fluid_dt / dem_dt is an integer (to 1e-6 relative).
// Most DEM sub-steps per fluid step (numerics.dt / numerics.dem_dt).
constexpr double kMaxDemSubSteps = 1e6;
int dem_sub_steps(double fluid_dt, double dem_dt);

}  // namespace rwmi::dem
