#include "solver/dem/dem_system.hpp"

#include <algorithm>
#include <cmath>

#include "solver/common/error.hpp"
#include "solver/dem/integrator.hpp"
#include "solver/dem/loops.hpp"
#include "solver/dem/time_step.hpp"

namespace rwmi::dem {

void DemConfig::validate(const RigidBodies& bodies, const std::vector<ContactShape>& shapes) const {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw InputError("numerics.dem_dt", format_number(dt), "> 0 s");
  if (!(safety > 0.0) || safety > 1.0)
    throw InputError("numerics.dem_safety", format_number(safety), "(0, 1]");
  if (materials.empty()) throw InputError("particles.materials", "[]", "at least one material");
  for (std::size_t m = 0; m < materials.size(); ++m)
    validate_material(materials[m], "particles.materials[" + std::to_string(m) + "]");
  for (std::size_t w = 0; w < walls.size(); ++w) {
    PlaneWall copy = walls[w];
    validate_wall(copy, "domain.walls[" + std::to_string(w) + "]");
    if (copy.material < 0 || copy.material >= static_cast<int>(materials.size()))
      throw InputError("domain.walls[" + std::to_string(w) + "].material",
                       std::to_string(copy.material),
                       "[0, " + std::to_string(materials.size() - 1) + "]");
  }
  double r_max = 0.0;
  for (const ContactShape& s : shapes) r_max = std::max(r_max, s.bounding_radius);
  for (int a = 0; a < 3; ++a) {
    if (!(domain.hi[a] > domain.lo[a]))
      throw InputError("domain.size", format_number(domain.hi[a] - domain.lo[a]), "> 0 m");
    if (domain.periodic[a] && domain.hi[a] - domain.lo[a] < 4.0 * r_max)
      throw InputError(
          "domain.periodic", format_number(domain.hi[a] - domain.lo[a]),
          "a periodic length >= 2 body diameters (" + format_number(4.0 * r_max) + " m)");
  }
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies.shape[i] < 0 || bodies.shape[i] >= static_cast<int>(shapes.size()))
      throw InputError("particles[" + std::to_string(i) + "].shape",
                       std::to_string(bodies.shape[i]),
                       "[0, " + std::to_string(shapes.size()) + ")");
    if (bodies.material[i] < 0 || bodies.material[i] >= static_cast<int>(materials.size()))
      throw InputError("particles[" + std::to_string(i) + "].material",
                       std::to_string(bodies.material[i]),
                       "[0, " + std::to_string(materials.size()) + ")");
  }
  if (bodies.size() > 0) {
    const double critical = critical_time_step(bodies, shapes, materials);
    if (dt > safety * critical)
      throw InputError("numerics.dem_dt", format_number(dt),
                       "(0, " + format_number(safety * critical) + "] s = numerics.dem_safety " +
                           format_number(safety) + " x critical step " + format_number(critical) +
                           " s from k_n and the smallest mass");
  }
}

DemSystem::DemSystem(DemConfig config, std::vector<ContactShape> shapes)
    : config_(std::move(config)), shapes_(std::move(shapes)) {
  config_.validate(RigidBodies{}, shapes_);
  for (std::size_t w = 0; w < config_.walls.size(); ++w)
    validate_wall(config_.walls[w], "domain.walls[" + std::to_string(w) + "]");
  for (const ContactShape& s : shapes_) shape_scale_.push_back(s.core_scale());
}

std::size_t DemSystem::add_body(int shape, int material, const Vec3& position,
                                const Quat& orientation, const Vec3& velocity,
                                const Vec3& angular_velocity_world) {
  if (shape < 0 || shape >= static_cast<int>(shapes_.size()))
    throw InputError("particles.shape", std::to_string(shape),
                     "[0, " + std::to_string(shapes_.size()) + ")");
  if (material < 0 || material >= static_cast<int>(config_.materials.size()))
    throw InputError("particles.material", std::to_string(material),
                     "[0, " + std::to_string(config_.materials.size()) + ")");
  const ContactShape& s = shapes_[shape];
  const double rho = config_.materials[material].density;
  BodyInit b;
  b.position = config_.domain.wrap(position);
  b.orientation = orientation;
  b.velocity = velocity;
  b.angular_velocity_world = angular_velocity_world;
  b.mass = rho * s.volume;
  b.inertia = rho * s.inertia_per_density;
  b.volume = s.volume;
  b.shape = shape;
  b.material = material;
  const std::size_t i = bodies_.add(b);
  core_offset_.push_back(core_points_.size());
  core_points_.resize(core_points_.size() + s.size());
  wall_history_.resize(bodies_.size() * config_.walls.size());
  forces_ready_ = false;
  return i;
}

double DemSystem::critical_time_step() const {
  return dem::critical_time_step(bodies_, shapes_, config_.materials);
}

Pose DemSystem::shape_frame_pose(std::size_t i) const {
  const ContactShape& s = shapes_[bodies_.shape[i]];
  Pose p;
  p.orientation = (bodies_.orientation[i] * s.shape_to_principal).normalized();
  p.position = bodies_.position[i] + bodies_.orientation[i] * s.shape_origin_in_principal;
  return p;
}

double DemSystem::total_energy() const {
  double e = total_kinetic_energy(bodies_) + stats_.contact_energy;
  const Vec3& g = config_.body_forces.gravity;
  for (std::size_t i = 0; i < bodies_.size(); ++i)
    e -= (bodies_.mass[i] - config_.body_forces.fluid_density * bodies_.volume[i]) *
         g.dot(bodies_.position[i]);
  return e;
}

void DemSystem::step() {
  if (!forces_ready_) compute_forces();
  const double dt = config_.dt;
  kick(bodies_, 0.5 * dt);
  drift(bodies_, dt);
  if (config_.domain.periodic[0] || config_.domain.periodic[1] || config_.domain.periodic[2])
    for_each_body(static_cast<index_t>(bodies_.size()), [&](index_t i) {
      bodies_.position[i] = config_.domain.wrap(bodies_.position[i]);
    });
  time_ += dt;
  ++steps_;
  compute_forces();
  kick(bodies_, 0.5 * dt);
}

void DemSystem::advance(int steps) {
  for (int s = 0; s < steps; ++s) step();
}

void DemSystem::compute_forces() {
  bodies_.clear_accumulators();
  stats_ = ContactStats{};
  pose_cores();
  pair_forces();
  wall_forces();
  add_body_forces(config_.body_forces, time_, bodies_);
  forces_ready_ = true;
}

}  // namespace rwmi::dem
