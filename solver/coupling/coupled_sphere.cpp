#include "solver/coupling/coupled_sphere.hpp"

namespace rwmi::coupling {

CoupledSphere::CoupledSphere(const lbm::LbmConfig& config, double radius,
                             const SphereMotion& motion, BounceBack rule)
    : fluid_(lbm::LbmSolver::create(config)),
      shapes_{Metaball({Vec3::Zero()}, {radius * radius})},
      motion_(motion) {
  FluidParticleParams params;
  params.rule = rule;
  coupling_ = std::make_unique<FluidParticleCoupling>(shapes_, *fluid_, params);
  Pose pose;
  pose.position = motion.centre;
  kin_.pose = {pose};
  kin_.shape = {0};
  kin_.centre = {motion.centre};
  kin_.velocity = {motion.velocity};
  kin_.angular_velocity = {motion.spin};
  kin_.moves = {static_cast<std::uint8_t>(motion.translates ? 1 : 0)};
  coupling_->update(kin_);  // the first mapping: its covered nodes are no mass change
  mismatches_ += coupling_->mismatches(kin_);
}

void CoupledSphere::update() {
  coupling_->update(kin_);
  mismatches_ += coupling_->mismatches(kin_);
  mass_change_ += coupling_->stats().mass_change();
}

void CoupledSphere::step() {
  if (motion_.translates && fluid_->step_count() > 0) {
    kin_.pose[0].position += motion_.velocity;  // dt = 1
    kin_.centre[0] = kin_.pose[0].position;
    update();
  }
  fluid_->step();
}

Vec3 CoupledSphere::force() const {
  std::vector<Vec3> f, t;
  coupling_->forces(f, t);
  return f[0];
}

Vec3 CoupledSphere::torque() const {
  std::vector<Vec3> f, t;
  coupling_->forces(f, t);
  return t[0];
}

Vec3 CoupledSphere::superficial_velocity() const {
  const auto& owner = coupling_->node_owner();
  Vec3 sum = Vec3::Zero();
  for (index_t n = 0; n < fluid_->node_count(); ++n) {
    if (owner[n] != -1) continue;
    double rho;
    Vec3 u;
    fluid_->moments(n, rho, u);
    sum += u;
  }
  return sum / static_cast<double>(fluid_->node_count());
}

}  // namespace rwmi::coupling
