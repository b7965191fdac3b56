// DemSystem checkpoints (dem_system.hpp): everything a step reads from the steps before.
#include "solver/dem/dem_system.hpp"

namespace rwmi::dem {

namespace {

void put_bodies(StateWriter& out, const RigidBodies& b) {
  out.put_vector(b.position);
  out.put_vector(b.orientation);
  out.put_vector(b.velocity);
  out.put_vector(b.angular_velocity);
  out.put_vector(b.mass);
  out.put_vector(b.inertia);
  out.put_vector(b.volume);
  out.put_vector(b.shape);
  out.put_vector(b.material);
  out.put_vector(b.fixed);
  out.put_vector(b.driven);
  out.put_vector(b.force);
  out.put_vector(b.torque);
  out.put_vector(b.contact_force);
  out.put_vector(b.external_force);
  out.put_vector(b.external_torque);
}

template <class T>
void get_sized(StateReader& in, std::vector<T>& v, std::size_t n, const char* name) {
  if constexpr (std::is_same_v<T, Vec3>)
    v = in.get_vec3_vector();
  else if constexpr (std::is_same_v<T, Quat>)
    v = in.get_quat_vector();
  else
    v = in.get_vector<T>();
  in.expect(v.size(), n, std::string("the length of the body array ") + name);
}

void get_bodies(StateReader& in, RigidBodies& b) {
  const std::size_t n = b.size();
  get_sized(in, b.position, n, "position");
  get_sized(in, b.orientation, n, "orientation");
  get_sized(in, b.velocity, n, "velocity");
  get_sized(in, b.angular_velocity, n, "angular_velocity");
  get_sized(in, b.mass, n, "mass");
  get_sized(in, b.inertia, n, "inertia");
  get_sized(in, b.volume, n, "volume");
  get_sized(in, b.shape, n, "shape");
  get_sized(in, b.material, n, "material");
  get_sized(in, b.fixed, n, "fixed");
  get_sized(in, b.driven, n, "driven");
  get_sized(in, b.force, n, "force");
  get_sized(in, b.torque, n, "torque");
  get_sized(in, b.contact_force, n, "contact_force");
  get_sized(in, b.external_force, n, "external_force");
  get_sized(in, b.external_torque, n, "external_torque");
}

void put_stats(StateWriter& out, const ContactStats& s) {
  for (std::size_t v : {s.candidate_pairs, s.contacts, s.wall_contacts, s.fallbacks, s.approximate,
                        s.failed, s.solved, s.iterations})
    out.put<std::uint64_t>(v);
  for (long v : {s.failed_i, s.failed_j, s.failed_wall}) out.put<std::int64_t>(v);
  out.put(s.max_overlap_ratio);
  out.put(s.contact_energy);
}

ContactStats get_stats(StateReader& in) {
  ContactStats s;
  for (std::size_t* v : {&s.candidate_pairs, &s.contacts, &s.wall_contacts, &s.fallbacks,
                         &s.approximate, &s.failed, &s.solved, &s.iterations})
    *v = static_cast<std::size_t>(in.get<std::uint64_t>());
  for (long* v : {&s.failed_i, &s.failed_j, &s.failed_wall})
    *v = static_cast<long>(in.get<std::int64_t>());
  s.max_overlap_ratio = in.get<double>();
  s.contact_energy = in.get<double>();
  return s;
}

}  // namespace

void DemSystem::save_state(StateWriter& out) const {
  out.put<std::uint64_t>(bodies_.size());
  out.put<std::uint64_t>(config_.walls.size());
  put_bodies(out, bodies_);
  out.put(time_);
  out.put<std::int64_t>(steps_);
  out.put<std::uint8_t>(forces_ready_ ? 1 : 0);
  put_stats(out, stats_);
  out.put<std::uint64_t>(history_.size());
  for (const PairHistory& h : history_) {
    out.put(h.i);
    out.put(h.j);
    out.put(h.spring);
    out.put(h.a_body);
    out.put(h.b_body);
    out.put(h.lambda);
    out.put(h.mu);
    out.put(h.clearance);
    out.put<std::uint8_t>(h.has_guess ? 1 : 0);
  }
  out.put<std::uint64_t>(wall_history_.size());
  for (const WallHistory& h : wall_history_) {
    out.put(h.spring);
    out.put(h.core_point_body);
    out.put<std::uint8_t>(h.has_guess ? 1 : 0);
  }
}

void DemSystem::restore_state(StateReader& in) {
  in.expect(in.get<std::uint64_t>(), bodies_.size(), "the number of bodies");
  in.expect(in.get<std::uint64_t>(), config_.walls.size(), "the number of walls");
  get_bodies(in, bodies_);
  time_ = in.get<double>();
  steps_ = static_cast<long>(in.get<std::int64_t>());
  forces_ready_ = in.get<std::uint8_t>() != 0;
  stats_ = get_stats(in);
  history_.resize(in.get_length(1));
  for (PairHistory& h : history_) {
    h.i = in.get<std::int32_t>();
    h.j = in.get<std::int32_t>();
    if (h.i < 0 || h.j <= h.i || static_cast<std::size_t>(h.j) >= bodies_.size())
      in.fail("a contact pair names bodies out of range");
    h.spring = in.get_vec3();
    h.a_body = in.get_vec3();
    h.b_body = in.get_vec3();
    h.lambda = in.get<double>();
    h.mu = in.get<double>();
    h.clearance = in.get<double>();
    h.has_guess = in.get<std::uint8_t>() != 0;
  }
  in.expect(in.get<std::uint64_t>(), wall_history_.size(), "the wall contact history length");
  for (WallHistory& h : wall_history_) {
    h.spring = in.get_vec3();
    h.core_point_body = in.get_vec3();
    h.has_guess = in.get<std::uint8_t>() != 0;
  }
}

}  // namespace rwmi::dem
