// DemSystem's force evaluation: posed cores, the narrow phase per candidate pair and per
// (body, wall), the contact law, and the serial sums in pair order (dem_system.hpp).
#include <algorithm>
#include <tuple>

#include "solver/dem/dem_system.hpp"
#include "solver/dem/loops.hpp"

namespace rwmi::dem {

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

DemSystem::PosedPair DemSystem::pose_pair(const CandidatePair& p) const {
  const std::size_t i = p.i, j = p.j;
  const ContactShape& s1 = shapes_[bodies_.shape[j]];
  // Body j's core points at its periodic image (per thread: valid until this thread's next pair).
  thread_local std::vector<Vec3> shifted;
  const Vec3* points1 = &core_points_[core_offset_[j]];
  if (!p.shift.isZero()) {
    shifted.assign(points1, points1 + s1.size());
    for (Vec3& x : shifted) x += p.shift;
    points1 = shifted.data();
  }
  PosedPair q;
  q.xi = bodies_.position[i];
  q.xj = bodies_.position[j] + p.shift;
  q.c0 = core_view(shapes_[bodies_.shape[i]], &core_points_[core_offset_[i]], q.xi, rotation_[i]);
  q.c1 = core_view(s1, points1, q.xj, rotation_[j]);
  return q;
}

// The clearance budget (cheapest test first): a pair apart at its last solve that cannot have
// closed the gap since is skipped without looking at its cores.
bool DemSystem::cannot_touch_yet(const CandidatePair& p, PairHistory& h) const {
  if (!(h.has_guess && h.clearance > 0.0)) return false;
  const std::size_t i = p.i, j = p.j;
  const double closing =
      (bodies_.velocity[j] - bodies_.velocity[i]).norm() +
      bodies_.angular_velocity[i].norm() * shapes_[bodies_.shape[i]].bounding_radius +
      bodies_.angular_velocity[j].norm() * shapes_[bodies_.shape[j]].bounding_radius;
  h.clearance -= config_.dt * closing;
  return h.clearance > 0.0;
}

PairGuess DemSystem::warm_guess(const CandidatePair& p, const PairHistory& h,
                                const PosedPair& q) const {
  PairGuess guess;
  if (!h.has_guess) return guess;
  const std::size_t i = p.i, j = p.j;
  guess.valid = true;
  guess.a = q.xi + rotation_[i] * h.a_body;
  guess.b = q.xj + rotation_[j] * h.b_body;
  guess.lambda = h.lambda;
  guess.mu = h.mu;
  // Global check of the warm solution (non-convex cores) every K steps, staggered by pair.
  const long k = std::max(1, config_.solver.global_check_interval);
  guess.global_check = (steps_ + static_cast<long>(i) + static_cast<long>(j)) % k == 0;
  return guess;
}

DemSystem::PairOutput DemSystem::solve_pair(const CandidatePair& p, PairHistory& h) const {
  PairOutput out;
  if (cannot_touch_yet(p, h)) {
    out.record.status = ContactStatus::kConverged;
    return out;  // keep the guess, skip the narrow phase
  }
  const std::size_t i = p.i, j = p.j;
  const ContactShape& s0 = shapes_[bodies_.shape[i]];
  const ContactShape& s1 = shapes_[bodies_.shape[j]];
  const PosedPair q = pose_pair(p);
  if (!cores_may_touch(q.c0, s0.dilation, q.c1, s1.dilation)) {
    h.has_guess = false;
    h.spring.setZero();
    out.record.status = ContactStatus::kConverged;
    return out;
  }
  out.record.solved = true;
  const PairGuess guess = warm_guess(p, h, q);
  const double scale = std::min(shape_scale_[bodies_.shape[i]], shape_scale_[bodies_.shape[j]]);
  const PairContact c = metaball_pair_contact(q.c0, s0.dilation, q.c1, s1.dilation, scale,
                                              h.has_guess ? &guess : nullptr, config_.solver);
  out.record.status = c.status;
  out.record.iterations = c.iterations;
  if (c.status == ContactStatus::kFailed) {
    h.has_guess = false;
    h.spring.setZero();
    return out;
  }
  h.has_guess = true;
  h.a_body = rotation_[i].transpose() * (c.a - q.xi);
  h.b_body = rotation_[j].transpose() * (c.b - q.xj);
  h.lambda = c.lambda;
  h.mu = c.mu;
  // The clearance budget must start from the global gap: a warm solution of a non-convex pair
  // can be a local closest pair whose gap overestimates the true one (then the pair would be
  // skipped while the cores interpenetrate elsewhere). Its gap is global for convex pairs, for
  // cold solves (global search) and on global-check steps; otherwise solve again next step.
  const bool global_gap =
      (q.c0.convex_core && q.c1.convex_core) || !guess.valid || guess.global_check;
  h.clearance = global_gap ? -c.overlap : 0.0;
  if (c.overlap <= 0.0) {
    h.spring.setZero();
    return out;
  }
  pair_contact_force(p, q, c, h, out);
  return out;
}

// The contact law (Eq. 5) at a touching pair; updates the tangential spring.
void DemSystem::pair_contact_force(const CandidatePair& p, const PosedPair& q, const PairContact& c,
                                   PairHistory& h, PairOutput& out) const {
  const std::size_t i = p.i, j = p.j;
  const ContactShape& s0 = shapes_[bodies_.shape[i]];
  const ContactShape& s1 = shapes_[bodies_.shape[j]];
  ContactKinematics k0 = kinematics(bodies_, rotation_, i, q.xi, c.point, c.normal, c.overlap);
  ContactKinematics k1 = kinematics(bodies_, rotation_, j, q.xj, c.point, c.normal, c.overlap);
  ContactKinematics k = k1;
  k.relative_velocity -= k0.relative_velocity;
  k.relative_angular_velocity -= k0.relative_angular_velocity;
  const double mi = bodies_.mass[i], mj = bodies_.mass[j];
  k.effective_mass = bodies_.prescribed_motion(i)   ? mj
                     : bodies_.prescribed_motion(j) ? mi
                                                    : mi * mj / (mi + mj);
  const double ri = s0.equivalent_radius(), rj = s1.equivalent_radius();
  k.effective_radius = ri * rj / (ri + rj);
  k.dt = config_.dt;
  const PairLaw law =
      combine(config_.materials[bodies_.material[i]], config_.materials[bodies_.material[j]]);
  const ContactResult r = contact_force(law, k, h.spring);
  out.record.touching = true;
  out.force_on_j = r.force;
  out.torque_on_j = (c.point - q.xj).cross(r.force) + r.rolling_torque;
  out.torque_on_i = -(c.point - q.xi).cross(r.force) - r.rolling_torque;
  out.record.overlap_ratio = c.overlap / std::min(s0.dilation, s1.dilation);
  out.record.energy = 0.5 * law.kn * c.overlap * c.overlap + 0.5 * law.kt * h.spring.squaredNorm();
}

void DemSystem::carry_pair_history() {
  const std::size_t np = pairs_.size();
  // Both lists are sorted by (i, j).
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
}

void DemSystem::add_stats(const SolveRecord& r) {
  stats_.iterations += r.iterations;
  stats_.solved += r.solved;
  stats_.fallbacks += r.status == ContactStatus::kFallback;
  stats_.approximate += r.status == ContactStatus::kApproximate;
  stats_.failed += r.status == ContactStatus::kFailed;
  if (!r.touching) return;
  ++stats_.contacts;
  stats_.max_overlap_ratio = std::max(stats_.max_overlap_ratio, r.overlap_ratio);
  stats_.contact_energy += r.energy;
}

void DemSystem::sum_pair_outputs() {
  for (std::size_t p = 0; p < outputs_.size(); ++p) {  // serial, in pair order: deterministic
    const PairOutput& o = outputs_[p];
    add_stats(o.record);
    if (o.record.status == ContactStatus::kFailed && stats_.failed_i < 0) {
      stats_.failed_i = static_cast<long>(pairs_[p].i);
      stats_.failed_j = static_cast<long>(pairs_[p].j);
    }
    if (!o.record.touching) continue;
    const std::size_t i = pairs_[p].i, j = pairs_[p].j;
    bodies_.force[i] -= o.force_on_j;
    bodies_.force[j] += o.force_on_j;
    bodies_.contact_force[i] -= o.force_on_j;
    bodies_.contact_force[j] += o.force_on_j;
    bodies_.torque[i] += o.torque_on_i;
    bodies_.torque[j] += o.torque_on_j;
  }
}

void DemSystem::pair_forces() {
  broad_phase_.find_pairs(config_.domain, bodies_.position, reach_, 0.0, pairs_);
  carry_pair_history();
  const std::size_t np = pairs_.size();
  outputs_.resize(np);
  for_each_pair(static_cast<index_t>(np),
                [&](index_t p) { outputs_[p] = solve_pair(pairs_[p], history_[p]); });
  stats_.candidate_pairs = np;
  sum_pair_outputs();
}

DemSystem::WallOutput DemSystem::solve_wall(std::size_t i, std::size_t w, const CoreView& c,
                                            WallHistory& h) const {
  const ContactShape& s = shapes_[bodies_.shape[i]];
  const Vec3 xi = bodies_.position[i];
  const PlaneWall& wall = config_.walls[w];
  WallOutput out;
  out.record.status = ContactStatus::kConverged;
  if (wall.distance(xi) >= s.bounding_radius) {
    h = WallHistory{};
    return out;
  }
  const Vec3 warm = xi + rotation_[i] * h.core_point_body;
  const PlaneContact pc =
      metaball_plane_contact(c, s.dilation, wall.point, wall.normal, shape_scale_[bodies_.shape[i]],
                             h.has_guess ? &warm : nullptr, config_.solver);
  out.record.status = pc.status;
  out.record.iterations = pc.iterations;
  if (pc.status == ContactStatus::kFailed) {
    h = WallHistory{};
    return out;
  }
  h.has_guess = true;
  h.core_point_body = rotation_[i].transpose() * (pc.core_point - xi);
  if (pc.overlap <= 0.0) {
    h.spring.setZero();
    return out;
  }
  ContactKinematics k = kinematics(bodies_, rotation_, i, xi, pc.point, pc.normal, pc.overlap);
  k.relative_velocity -= wall.velocity;
  k.effective_mass = bodies_.mass[i];
  k.effective_radius = s.equivalent_radius();
  k.dt = config_.dt;
  const PairLaw law =
      combine(config_.materials[bodies_.material[i]], config_.materials[wall.material]);
  const ContactResult r = contact_force(law, k, h.spring);
  out.record.touching = true;
  out.force = r.force;
  out.torque = (pc.point - xi).cross(r.force) + r.rolling_torque;
  out.record.overlap_ratio = pc.overlap / s.dilation;
  out.record.energy =
      0.5 * law.kn * pc.overlap * pc.overlap + 0.5 * law.kt * h.spring.squaredNorm();
  return out;
}

void DemSystem::sum_wall_outputs() {
  const std::size_t nw = config_.walls.size();
  for (std::size_t i = 0; i < bodies_.size(); ++i) {  // serial, in body order: deterministic
    for (std::size_t w = 0; w < nw; ++w) {
      const WallOutput& o = wall_outputs_[i * nw + w];
      add_stats(o.record);
      if (o.record.status == ContactStatus::kFailed && stats_.failed_i < 0) {
        stats_.failed_i = static_cast<long>(i);
        stats_.failed_wall = static_cast<long>(w);
      }
      if (!o.record.touching) continue;
      ++stats_.wall_contacts;
      bodies_.force[i] += o.force;
      bodies_.contact_force[i] += o.force;
      bodies_.torque[i] += o.torque;
    }
  }
}

void DemSystem::wall_forces() {
  const std::size_t nw = config_.walls.size();
  if (nw == 0) return;
  const index_t n = static_cast<index_t>(bodies_.size());
  wall_outputs_.resize(n * nw);
  for_each_body(n, [&](index_t i) {
    const CoreView c = core_view(shapes_[bodies_.shape[i]], &core_points_[core_offset_[i]],
                                 bodies_.position[i], rotation_[i]);
    for (std::size_t w = 0; w < nw; ++w)
      wall_outputs_[i * nw + w] = solve_wall(i, w, c, wall_history_[i * nw + w]);
  });
  sum_wall_outputs();
}

}  // namespace rwmi::dem
