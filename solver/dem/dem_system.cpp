#include "solver/dem/dem_system.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"
#include "solver/dem/integrator.hpp"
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
          "a periodic length >= 2 particle diameters (" + format_number(4.0 * r_max) + " m)");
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

std::size_t DemSystem::add_particle(int shape, int material, const Vec3& position,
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

void DemSystem::pose_cores() {
  const index_t n = static_cast<index_t>(bodies_.size());
  rotation_.resize(n);
  reach_.resize(n);
  for_each_body(n, [&](index_t i) {
    rotation_[i] = bodies_.rotation(i);
    const ContactShape& s = shapes_[bodies_.shape[i]];
    reach_[i] = s.bounding_radius;
    pose_core_points(s, bodies_.position[i], rotation_[i], &core_points_[core_offset_[i]]);
  });
}

namespace {
ContactKinematics kinematics(const RigidBodies& b, const std::vector<Mat3>& rot, std::size_t i,
                             const Vec3& xi, const Vec3& point, const Vec3& normal,
                             double overlap) {
  ContactKinematics k;
  k.normal = normal;
  k.overlap = overlap;
  k.relative_velocity = b.velocity[i] + (rot[i] * b.angular_velocity[i]).cross(point - xi);
  k.relative_angular_velocity = rot[i] * b.angular_velocity[i];
  return k;
}
}  // namespace

DemSystem::PairOutput DemSystem::solve_pair(const CandidatePair& p, PairHistory& h) const {
  PairOutput out;
  const std::size_t i = p.i, j = p.j;
  const ContactShape& s0 = shapes_[bodies_.shape[i]];
  const ContactShape& s1 = shapes_[bodies_.shape[j]];
  thread_local std::vector<Vec3> shifted;
  const Vec3* points1 = &core_points_[core_offset_[j]];
  if (!p.shift.isZero()) {
    shifted.assign(points1, points1 + s1.size());
    for (Vec3& x : shifted) x += p.shift;
    points1 = shifted.data();
  }
  const Vec3 xi = bodies_.position[i], xj = bodies_.position[j] + p.shift;
  const CoreView c0 = core_view(s0, &core_points_[core_offset_[i]], xi, rotation_[i]);
  const CoreView c1 = core_view(s1, points1, xj, rotation_[j]);
  // The clearance budget first (cheapest): a pair apart at its last solve that cannot have
  // closed the gap since is skipped without looking at its cores.
  if (h.has_guess && h.clearance > 0.0) {
    const double closing = (bodies_.velocity[j] - bodies_.velocity[i]).norm() +
                           bodies_.angular_velocity[i].norm() * s0.bounding_radius +
                           bodies_.angular_velocity[j].norm() * s1.bounding_radius;
    h.clearance -= config_.dt * closing;
    if (h.clearance > 0.0) {
      out.status = ContactStatus::kConverged;
      return out;  // cannot touch yet: keep the guess, skip the narrow phase
    }
  }
  if (!cores_may_touch(c0, s0.dilation, c1, s1.dilation)) {
    h.has_guess = false;
    h.spring.setZero();
    out.status = ContactStatus::kConverged;
    return out;
  }
  out.solved = true;
  PairGuess guess;
  if (h.has_guess) {
    guess.valid = true;
    guess.a = xi + rotation_[i] * h.a_body;
    guess.b = xj + rotation_[j] * h.b_body;
    guess.lambda = h.lambda;
    guess.mu = h.mu;
    // Global check of the warm solution (non-convex cores) every K steps, staggered by pair.
    const long k = std::max(1, config_.solver.global_check_interval);
    guess.global_check = (steps_ + static_cast<long>(i) + static_cast<long>(j)) % k == 0;
  }
  const double scale = std::min(shape_scale_[bodies_.shape[i]], shape_scale_[bodies_.shape[j]]);
  const PairContact c = metaball_pair_contact(c0, s0.dilation, c1, s1.dilation, scale,
                                              h.has_guess ? &guess : nullptr, config_.solver);
  out.status = c.status;
  out.iterations = c.iterations;
  if (c.status == ContactStatus::kFailed) {
    h.has_guess = false;
    h.spring.setZero();
    return out;
  }
  h.has_guess = true;
  h.a_body = rotation_[i].transpose() * (c.a - xi);
  h.b_body = rotation_[j].transpose() * (c.b - xj);
  h.lambda = c.lambda;
  h.mu = c.mu;
  // The clearance budget must start from the global gap: a warm solution of a non-convex pair
  // can be a local closest pair whose gap overestimates the true one (then the pair would be
  // skipped while the cores interpenetrate elsewhere). Its gap is global for convex pairs, for
  // cold solves (global search) and on global-check steps; otherwise solve again next step.
  const bool global_gap = (c0.convex_core && c1.convex_core) || !guess.valid || guess.global_check;
  h.clearance = global_gap ? -c.overlap : 0.0;
  if (c.overlap <= 0.0) {
    h.spring.setZero();
    return out;
  }
  ContactKinematics k0 = kinematics(bodies_, rotation_, i, xi, c.point, c.normal, c.overlap);
  ContactKinematics k1 = kinematics(bodies_, rotation_, j, xj, c.point, c.normal, c.overlap);
  ContactKinematics k = k1;
  k.relative_velocity -= k0.relative_velocity;
  k.relative_angular_velocity -= k0.relative_angular_velocity;
  const double mi = bodies_.mass[i], mj = bodies_.mass[j];
  k.effective_mass = bodies_.fixed[i] ? mj : bodies_.fixed[j] ? mi : mi * mj / (mi + mj);
  const double ri = s0.equivalent_radius(), rj = s1.equivalent_radius();
  k.effective_radius = ri * rj / (ri + rj);
  k.dt = config_.dt;
  const PairLaw law =
      combine(config_.materials[bodies_.material[i]], config_.materials[bodies_.material[j]]);
  const ContactResult r = contact_force(law, k, h.spring);
  out.touching = true;
  out.force = r.force;
  out.torque_j = (c.point - xj).cross(r.force) + r.rolling_torque;
  out.torque_i = -(c.point - xi).cross(r.force) - r.rolling_torque;
  out.overlap_ratio = c.overlap / std::min(s0.dilation, s1.dilation);
  out.energy = 0.5 * law.kn * c.overlap * c.overlap + 0.5 * law.kt * h.spring.squaredNorm();
  return out;
}

void DemSystem::pair_forces() {
  broad_phase_.find_pairs(config_.domain, bodies_.position, reach_, 0.0, pairs_);
  const std::size_t np = pairs_.size();
  // Carry the history of pairs that persist (both lists are sorted by (i, j)).
  new_history_.resize(np);
  std::size_t k = 0;
  for (std::size_t p = 0; p < np; ++p) {
    const auto key = std::make_tuple(pairs_[p].i, pairs_[p].j);
    while (k < history_.size() && std::make_tuple(history_[k].i, history_[k].j) < key) ++k;
    if (k < history_.size() && std::make_tuple(history_[k].i, history_[k].j) == key) {
      new_history_[p] = history_[k];
    } else {
      new_history_[p] = PairHistory{};
      new_history_[p].i = pairs_[p].i;
      new_history_[p].j = pairs_[p].j;
    }
  }
  history_.swap(new_history_);
  outputs_.resize(np);
  for_each_body(static_cast<index_t>(np),
                [&](index_t p) { outputs_[p] = solve_pair(pairs_[p], history_[p]); });
  stats_.candidate_pairs = np;
  for (std::size_t p = 0; p < np; ++p) {  // serial, in pair order: deterministic sums
    const PairOutput& o = outputs_[p];
    stats_.iterations += o.iterations;
    stats_.solved += o.solved;
    stats_.fallbacks += o.status == ContactStatus::kFallback;
    stats_.approximate += o.status == ContactStatus::kApproximate;
    stats_.failed += o.status == ContactStatus::kFailed;
    if (!o.touching) continue;
    ++stats_.contacts;
    stats_.max_overlap_ratio = std::max(stats_.max_overlap_ratio, o.overlap_ratio);
    stats_.contact_energy += o.energy;
    const std::size_t i = pairs_[p].i, j = pairs_[p].j;
    bodies_.force[i] -= o.force;
    bodies_.force[j] += o.force;
    bodies_.torque[i] += o.torque_i;
    bodies_.torque[j] += o.torque_j;
  }
}

void DemSystem::wall_forces() {
  const std::size_t nw = config_.walls.size();
  if (nw == 0) return;
  const index_t n = static_cast<index_t>(bodies_.size());
  wall_outputs_.resize(n * nw);
  for_each_body(n, [&](index_t i) {
    const ContactShape& s = shapes_[bodies_.shape[i]];
    const Vec3 xi = bodies_.position[i];
    const CoreView c = core_view(s, &core_points_[core_offset_[i]], xi, rotation_[i]);
    for (std::size_t w = 0; w < nw; ++w) {
      const PlaneWall& wall = config_.walls[w];
      WallHistory& h = wall_history_[i * nw + w];
      PairOutput& out = wall_outputs_[i * nw + w];
      out = PairOutput{};
      out.status = ContactStatus::kConverged;
      if (wall.distance(xi) >= s.bounding_radius) {
        h = WallHistory{};
        continue;
      }
      const Vec3 warm = xi + rotation_[i] * h.core_point_body;
      const PlaneContact pc = metaball_plane_contact(c, s.dilation, wall.point, wall.normal,
                                                     shape_scale_[bodies_.shape[i]],
                                                     h.has_guess ? &warm : nullptr, config_.solver);
      out.status = pc.status;
      out.iterations = pc.iterations;
      if (pc.status == ContactStatus::kFailed) {
        h = WallHistory{};
        continue;
      }
      h.has_guess = true;
      h.core_point_body = rotation_[i].transpose() * (pc.core_point - xi);
      if (pc.overlap <= 0.0) {
        h.spring.setZero();
        continue;
      }
      ContactKinematics k = kinematics(bodies_, rotation_, i, xi, pc.point, pc.normal, pc.overlap);
      k.relative_velocity -= wall.velocity;
      k.effective_mass = bodies_.mass[i];
      k.effective_radius = s.equivalent_radius();
      k.dt = config_.dt;
      const PairLaw law =
          combine(config_.materials[bodies_.material[i]], config_.materials[wall.material]);
      const ContactResult r = contact_force(law, k, h.spring);
      out.touching = true;
      out.force = r.force;
      out.torque_j = (pc.point - xi).cross(r.force) + r.rolling_torque;
      out.overlap_ratio = pc.overlap / s.dilation;
      out.energy = 0.5 * law.kn * pc.overlap * pc.overlap + 0.5 * law.kt * h.spring.squaredNorm();
    }
  });
  for (index_t i = 0; i < n; ++i) {
    for (std::size_t w = 0; w < nw; ++w) {
      const PairOutput& o = wall_outputs_[i * nw + w];
      stats_.iterations += o.iterations;
      stats_.fallbacks += o.status == ContactStatus::kFallback;
      stats_.approximate += o.status == ContactStatus::kApproximate;
      stats_.failed += o.status == ContactStatus::kFailed;
      if (!o.touching) continue;
      ++stats_.contacts;
      ++stats_.wall_contacts;
      stats_.max_overlap_ratio = std::max(stats_.max_overlap_ratio, o.overlap_ratio);
      stats_.contact_energy += o.energy;
      bodies_.force[i] += o.force;
      bodies_.torque[i] += o.torque_j;
    }
  }
}

}  // namespace rwmi::dem
