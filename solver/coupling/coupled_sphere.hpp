#pragma once
// One metaball sphere (f = a^2 / r^2, surface f = 1 at r = a) coupled to a D3Q19 lattice in
// lattice units (dx = dt = rho0 = 1): the fixed, spinning or translating sphere of the
// fluid-particle validations (tests/validation/coupling) and of the coupled stability map
// (`rwmi study stability`, pipelines/stability). Each step maps it (a moving one: at its new
// position), steps the fluid and reads the hydrodynamic force and torque from the momentum
// exchange.
#include <cstdint>
#include <memory>
#include <vector>

#include "solver/coupling/fluid_particle.hpp"
#include "solver/lbm/lbm_solver.hpp"
#include "solver/shape/metaball.hpp"

namespace rwmi::coupling {

struct SphereMotion {
  Vec3 centre = Vec3::Zero();    // lattice units, node i has its centre at i + 1/2
  Vec3 velocity = Vec3::Zero();  // translation, lattice units (moving: re-mapped every step)
  Vec3 spin = Vec3::Zero();      // angular velocity, world frame (the wall velocity w x r)
  bool translates = false;
};

class CoupledSphere {
 public:
  CoupledSphere(const lbm::LbmConfig& config, double radius, const SphereMotion& motion,
                BounceBack rule);

  // Moves a translating sphere by its velocity (re-mapping it), then one lattice step.
  void step();
  Vec3 force() const;   // hydrodynamic force of the last step, lattice units
  Vec3 torque() const;  // about the centre
  // Mean velocity over all nodes (solid ones count 0): the superficial velocity.
  Vec3 superficial_velocity() const;
  lbm::LbmSolver& fluid() { return *fluid_; }
  const FluidParticleCoupling& coupling() const { return *coupling_; }
  // Solid-map mismatches summed over every check (one after each update).
  std::uint64_t mismatches() const { return mismatches_; }
  double mass_change() const { return mass_change_; }  // sum of the updates' mass_change()
  std::uint64_t solid_nodes() const { return coupling_->stats().solid_nodes; }

 private:
  void update();

  std::unique_ptr<lbm::LbmSolver> fluid_;
  std::vector<Metaball> shapes_;
  std::unique_ptr<FluidParticleCoupling> coupling_;
  BodyKinematics kin_;
  SphereMotion motion_;
  std::uint64_t mismatches_ = 0;
  double mass_change_ = 0.0;
};

}  // namespace rwmi::coupling
