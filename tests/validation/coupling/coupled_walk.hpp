#pragma once
// The random walk with a fixed body, through the public API only: rwmi::random_walk_step (with
// particles.track_previous) then coupling::SoluteBodyInteraction::apply, the way the time loop
// runs the solute stage. After every step it asserts (gtest) validation 1 of issue 12: no solute
// particle inside a body, and the ledger equals the stored count.
#include <vector>

#include "solver/coupling/solute_particle.hpp"
#include "solver/rwm/random_walk.hpp"

namespace rwmi::validation {

struct CoupledWalk {
  std::vector<Metaball> shapes;
  coupling::BodyPoses poses;  // the same at t and t + dt: fixed bodies
  SoluteDomain domain;
  RandomWalkParams walk;
  SoluteParticles particles;
  SoluteLedger ledger;
  coupling::SoluteBodyStats stats;  // summed over the steps run
  long step = 0;                    // next step number
};

// One body: a sphere metaball (one control point of weight R², surface |x − c| = R) at `centre`.
void add_fixed_sphere(CoupledWalk& w, const Vec3& centre, double radius);

// Runs `steps` steps (removing particles inside a body before the first one, as the time loop
// does) with the gtest checks above.
void run_coupled(CoupledWalk& w, int steps);

double normal_cdf(double z);

}  // namespace rwmi::validation
