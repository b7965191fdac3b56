#pragma once
// LatticeSolver<T> checkpoints: the populations exactly as stored (precision T, the AA phase
// given by the step count), the reference path's second lattice, and the particle links as
// last committed (with the fields the solver filled in, restored without completing them
// again, so a restart streams exactly as the uninterrupted run). Included by
// lattice_solver_{float,double}.cpp only.
#include <cstring>

#include "solver/lbm/lattice_solver.hpp"

namespace rwmi::lbm {

namespace detail {

inline void put_link(StateWriter& out, const BoundaryLink& b) {
  out.put<std::int64_t>(b.node);
  out.put<std::int32_t>(b.dir);
  out.put(b.q);
  out.put(b.wall_velocity);
  out.put(static_cast<std::uint8_t>(b.rule));
  // Bit 0: second_node; bit 1: not counted (a halo node's link), so that older checkpoints
  // (0 or 1) read as counted.
  out.put<std::uint8_t>(static_cast<std::uint8_t>((b.second_node ? 1 : 0) | (b.counted ? 0 : 2)));
  out.put(b.wall_density);
  out.put(b.arm);
  out.put<std::int64_t>(b.partner);
  out.put<std::int64_t>(b.minus);
  out.put<std::int64_t>(b.back);
  out.put(b.moment_node);
  out.put(b.moment_back);
}

inline BoundaryLink get_link(StateReader& in) {
  BoundaryLink b;
  b.node = in.get<std::int64_t>();
  b.dir = in.get<std::int32_t>();
  b.q = in.get<double>();
  b.wall_velocity = in.get_vec3();
  b.rule = static_cast<LinkRule>(in.get<std::uint8_t>());
  const std::uint8_t flags = in.get<std::uint8_t>();
  b.second_node = (flags & 1) != 0;
  b.counted = (flags & 2) == 0;
  b.wall_density = in.get<double>();
  b.arm = in.get_vec3();
  b.partner = in.get<std::int64_t>();
  b.minus = in.get<std::int64_t>();
  b.back = in.get<std::int64_t>();
  b.moment_node = in.get<std::int32_t>();
  b.moment_back = in.get<std::int32_t>();
  return b;
}

}  // namespace detail

template <class T>
void LatticeSolver<T>::save_state(StateWriter& out) const {
  out.put<std::uint32_t>(sizeof(T));
  out.put<std::int64_t>(steps_);
  out.put_bytes_by_reference(a_.data(), a_.size() * sizeof(T));  // not copied
  out.put_bytes_by_reference(b_.data(), b_.size() * sizeof(T));
  out.put<std::uint64_t>(particle_links_.size());
  for (const LinkGroup& g : particle_links_) {
    out.put<std::uint64_t>(g.links.size());
    for (const BoundaryLink& b : g.links) detail::put_link(out, b);
  }
}

template <class T>
void LatticeSolver<T>::restore_state(StateReader& in) {
  in.expect(in.get<std::uint32_t>(), sizeof(T), "the population precision (bytes)");
  steps_ = static_cast<long>(in.get<std::int64_t>());
  in.get_bytes_into(a_.data(), a_.size() * sizeof(T));
  in.get_bytes_into(b_.data(), b_.size() * sizeof(T));
  const std::size_t groups = in.get_length(8);
  particle_links_.assign(groups, {});
  for (LinkGroup& g : particle_links_) {
    g.links.resize(in.get_length(8));
    for (BoundaryLink& b : g.links) {
      b = detail::get_link(in);
      if (!valid_particle_link(b)) in.fail("a particle link is out of range");
    }
  }
  // The layout of commit_link_groups without completing the links again (complete_particle_link
  // is not idempotent where x - e_d crosses a domain face).
  particle_offset_.assign(groups + 1, static_cast<index_t>(fixed_links_.size()));
  bool reads_moments = false;
  for (std::size_t g = 0; g < groups; ++g) {
    particle_offset_[g + 1] =
        particle_offset_[g] + static_cast<index_t>(particle_links_[g].links.size());
    for (const BoundaryLink& b : particle_links_[g].links)
      reads_moments = reads_moments || b.rule == LinkRule::kVelocityInterpolated;
  }
  moment_nodes_.clear();
  if (reads_moments) index_moment_nodes();
  particle_exact_.assign(groups, {});
  particle_momentum_from_exact();  // zero
  state_changed();
}

}  // namespace rwmi::lbm
