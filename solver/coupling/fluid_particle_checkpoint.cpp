// FluidParticleCoupling checkpoints (fluid_particle.hpp).
#include "solver/coupling/fluid_particle.hpp"

namespace rwmi::coupling {

namespace {

void put_kinematics(StateWriter& out, const BodyKinematics& k) {
  out.put<std::uint64_t>(k.size());
  for (const Pose& p : k.pose) out.put(p);
  out.put_vector(k.shape);
  out.put_vector(k.centre);
  out.put_vector(k.velocity);
  out.put_vector(k.angular_velocity);
  out.put_vector(k.moves);
}

BodyKinematics get_kinematics(StateReader& in, std::size_t bodies) {
  BodyKinematics k;
  in.expect(in.get<std::uint64_t>(), bodies, "the number of bodies of the last mapping");
  k.pose.resize(bodies);
  for (Pose& p : k.pose) p = in.get_pose();
  k.shape = in.get_vector<int>();
  k.centre = in.get_vec3_vector();
  k.velocity = in.get_vec3_vector();
  k.angular_velocity = in.get_vec3_vector();
  k.moves = in.get_vector<std::uint8_t>();
  for (std::size_t n : {k.shape.size(), k.centre.size(), k.velocity.size(),
                        k.angular_velocity.size(), k.moves.size()})
    in.expect(n, bodies, "the length of the last mapping's body arrays");
  return k;
}

void put_counts(StateWriter& out, const MappingStats& s) {
  for (std::uint64_t v : {s.nodes_tested, s.f_evaluations, s.covered, s.uncovered, s.refill_bounce,
                          s.refill_equilibrium, s.links, s.solid_nodes})
    out.put(v);
  out.put(s.mass_covered);
  out.put(s.mass_refilled);
}

MappingStats get_counts(StateReader& in) {
  MappingStats s;
  for (std::uint64_t* v : {&s.nodes_tested, &s.f_evaluations, &s.covered, &s.uncovered,
                           &s.refill_bounce, &s.refill_equilibrium, &s.links, &s.solid_nodes})
    *v = in.get<std::uint64_t>();
  s.mass_covered = in.get<double>();
  s.mass_refilled = in.get<double>();
  return s;
}

}  // namespace

void FluidParticleCoupling::save_state(StateWriter& out) const {
  out.put_vector(owner_);
  out.put<std::uint64_t>(solid_of_.size());
  for (const std::vector<index_t>& nodes : solid_of_) out.put_vector(nodes);
  out.put_vector(link_evaluations_);
  out.put<std::uint64_t>(last_.size());
  for (const BodyKinematics& k : last_) put_kinematics(out, k);
  put_counts(out, stats_);
}

void FluidParticleCoupling::restore_state(StateReader& in) {
  std::vector<std::int32_t> owner = in.get_vector<std::int32_t>();
  in.expect(owner.size(), owner_.size(), "the number of lattice nodes in the solid map");
  owner_ = std::move(owner);
  const std::size_t bodies = in.get_length(8);
  solid_of_.assign(bodies, {});
  for (std::vector<index_t>& nodes : solid_of_) {
    nodes = in.get_vector<index_t>();
    for (const index_t n : nodes)
      if (n < 0 || n >= static_cast<index_t>(owner_.size()))
        in.fail("a solid node is out of the lattice");
  }
  link_evaluations_ = in.get_vector<std::uint64_t>();
  in.expect(link_evaluations_.size(), bodies, "the number of bodies with links");
  spare_links_.assign(bodies, {});
  // Not saved: the restored links are checked when next handed over, whatever their flag was.
  links_prepared_.assign(bodies, 0);
  const std::size_t updates = in.get_length(8);
  if (updates > 1) in.fail("more than one last mapping");
  last_.clear();
  for (std::size_t u = 0; u < updates; ++u) last_.push_back(get_kinematics(in, bodies));
  stats_ = get_counts(in);
  previous_stats_ = stats_;
}

}  // namespace rwmi::coupling
