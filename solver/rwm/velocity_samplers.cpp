#include "solver/rwm/velocity_samplers.hpp"

namespace rwmi {

bool is_lattice_sampler(const VelocitySampler& sampler) {
  return std::holds_alternative<LatticeVelocityField>(sampler) ||
         std::holds_alternative<LatticeVelocityFieldF>(sampler);
}

Vec3 velocity_at(const VelocitySampler& sampler, const Vec3& p) {
  Vec3 u;
  std::visit([&](const auto& s) { s.sample(p.x(), p.y(), p.z(), u.x(), u.y(), u.z()); }, sampler);
  return u;
}

}  // namespace rwmi
