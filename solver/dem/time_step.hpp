#pragma once
// DEM time step: stability estimate and sub-stepping inside a fluid step.
//
// A linear contact of stiffness k between two bodies of mass m and smallest principal moment I,
// with lever arm r (the bounding radius), has the highest angular frequency
//   omega^2 = k (2/m + 2 r^2 / I)  (translation plus rotation of both bodies),
// and velocity Verlet is stable for dt < 2/omega (the critical step). The allowed step is
// safety * critical (default 0.2: ~15 steps per contact for spheres, which keeps the
// restitution of the spring-dashpot within 1%).
#include <vector>

#include "solver/dem/contact_law.hpp"
#include "solver/dem/contact_shape.hpp"
#include "solver/dem/rigid_body.hpp"

namespace rwmi::dem {

// Critical step over all bodies and the stiffest material (inf when there are no bodies).
double critical_time_step(const RigidBodies& bodies, const std::vector<ContactShape>& shapes,
                          const std::vector<Material>& materials);
// Critical step for one body type: mass m, smallest moment I, lever r, stiffness k.
double critical_time_step(double mass, double min_inertia, double lever, double stiffness);

// Number of DEM sub-steps per fluid step; throws rwmi::InputError("numerics.dem_dt") unless
// fluid_dt / dem_dt is an integer (to 1e-6 relative).
// Most DEM sub-steps per fluid step (numerics.dt / numerics.dem_dt).
constexpr double kMaxDemSubSteps = 1e6;
int dem_sub_steps(double fluid_dt, double dem_dt);

}  // namespace rwmi::dem
