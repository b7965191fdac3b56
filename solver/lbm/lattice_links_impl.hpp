#pragma once
// LatticeSolver<T> members: building the boundary links (boundary_links.hpp) from the domain
// faces, the solid flags and the particle coupling; applying them is in
// lattice_link_rules_impl.hpp. Included by lattice_solver_{float,double}.cpp only.
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <mutex>
#include <string>
#include <type_traits>
#include <utility>

#include "solver/common/error.hpp"
#include "solver/lbm/lattice_solver.hpp"

namespace rwmi::lbm {
namespace detail {

// Link-rule priority where a link crosses two faces at an edge or corner: the stationary wall
// wins, then the moving wall, the inlet, the outlet.
inline int priority(BoundaryKind k) {
  switch (k) {
    case BoundaryKind::kNoSlip:
      return 4;
    case BoundaryKind::kMovingWall:
      return 3;
    case BoundaryKind::kVelocityInlet:
      return 2;
    case BoundaryKind::kPressureOutlet:
      return 1;
    default:
      return 0;
  }
}

// Momentum groups: the six domain faces (0..5), the solid-flag surface, then the particles.
constexpr int kSolidGroup = 6;
constexpr int kFirstParticleGroup = 7;

}  // namespace detail

// ---------------------------------------------------------------- building links

template <class T>
void LatticeSolver<T>::rebuild_links() {
  if (solid_.size() != static_cast<std::size_t>(nodes_)) solid_.assign(nodes_, 0);
  find_solid_runs();
  fixed_links_.clear();
  for (index_t n = 0; n < nodes_; ++n) {
    if (solid_[n]) continue;
    for (int d = 1; d < kQ; ++d) {
      const int face = crossed_face(n, d);
      if (face < 0 && !solid_[neighbour(n, kE[d][0], kE[d][1], kE[d][2])]) continue;
      fixed_links_.push_back(face_or_solid_link(n, d, face));
    }
  }
  // Direction-major order: consecutive links then walk one population block at a constant
  // stride (a face's nodes), which the hardware prefetchers follow; node-major order would
  // jump between five blocks at every link.
  std::stable_sort(fixed_links_.begin(), fixed_links_.end(),
                   [](const Link& a, const Link& b) { return a.dir < b.dir; });
  split_plain_links();
  fuse_particle_writes_ = std::none_of(fixed_links_.begin(), fixed_links_.end(), [](const Link& l) {
    return l.rule == LinkRule::kAntiBounceBack;
  });
  particle_links_.clear();
  commit_link_groups();
}

// Runs of solid nodes along x; the row ends x = 0 and N_x - 1 (x-wrapped in the odd step) are
// runs of their own.
template <class T>
void LatticeSolver<T>::find_solid_runs() {
  solid_runs_.clear();
  index_t saved = 0;
  const int nx = n_[0];
  for (index_t r = 0; r < nodes_ / nx; ++r)
    for (int x = 0; x < nx;) {
      if (!solid_[r * nx + x]) {
        ++x;
        continue;
      }
      int end = x + 1;
      if (x > 0)
        while (end < nx - 1 && solid_[r * nx + end]) ++end;
      solid_runs_.push_back({r, x, end, saved});
      saved += static_cast<index_t>(kQ) * (end - x);
      x = end;
    }
  solid_saved_.resize(static_cast<std::size_t>(saved));
  has_solid_ = saved > 0;
}

template <class T>
int LatticeSolver<T>::crossed_face(index_t n, int dir) const {
  const int c[3] = {static_cast<int>(n % n_[0]), static_cast<int>((n / n_[0]) % n_[1]),
                    static_cast<int>(n / (static_cast<index_t>(n_[0]) * n_[1]))};
  int face = -1;
  for (int a = 0; a < 3; ++a) {
    const int t = c[a] + kE[dir][a];
    if (!beyond_linked_face(a, t)) continue;  // inside, periodic or a block side (the halo)
    const int f = 2 * a + (t < 0 ? 0 : 1);
    if (face < 0 ||
        detail::priority(config_.faces[f].kind) > detail::priority(config_.faces[face].kind))
      face = f;
  }
  return face;
}

// The link of fluid node n in direction dir into a domain face (face >= 0) or a solid node.
template <class T>
typename LatticeSolver<T>::Link LatticeSolver<T>::face_or_solid_link(index_t n, int dir,
                                                                     int face) const {
  Link l{};
  l.node = n;
  l.partner = neighbour(n, kE[dir][0], kE[dir][1], kE[dir][2]);
  const index_t back = neighbour(n, -kE[dir][0], -kE[dir][1], -kE[dir][2]);
  l.back = (crosses_wall(n, kOpp[dir]) || solid_[back]) ? -1 : back;
  l.minus = back;
  l.q = T(0.5);
  l.dir = static_cast<std::int8_t>(dir);
  l.wall_density = T(1);
  l.rule = LinkRule::kBounceBack;
  l.group = detail::kSolidGroup;
  if (face < 0) return l;
  const FaceCondition& b = config_.faces[face];
  const auto& u = config_.units;
  l.group = face;
  if (b.kind == BoundaryKind::kMovingWall || b.kind == BoundaryKind::kVelocityInlet)
    for (int a = 0; a < 3; ++a)
      l.wall_velocity[a] = static_cast<T>(u.velocity_to_lattice(b.velocity[a]));
  if (b.kind == BoundaryKind::kPressureOutlet) {
    l.rule = LinkRule::kAntiBounceBack;
    l.wall_density = static_cast<T>(1.0 + b.pressure / u.pressure_to_si(1.0) / kCs2);
  }
  return l;
}

template <class T>
void LatticeSolver<T>::set_solid(const std::vector<std::uint8_t>& solid) {
  if (solid.size() != static_cast<std::size_t>(nodes_))
    throw InputError("fluid.solid", std::to_string(solid.size()) + " flags",
                     std::to_string(nodes_) + " flags, one per node");
  solid_ = solid;
  rebuild_links();
  state_changed();  // solid nodes now report rho0 and zero velocity
}

template <class T>
bool LatticeSolver<T>::valid_particle_link(const BoundaryLink& b) const {
  return b.node >= 0 && b.node < nodes_ && b.dir >= 1 && b.dir < kQ && b.q > 0 && b.q <= 1 &&
         b.partner < nodes_ && b.minus < nodes_;
}

template <class T>
void LatticeSolver<T>::refuse_particle_link(const BoundaryLink& b) const {
  throw InputError("coupling.links",
                   "node " + std::to_string(b.node) + " dir " + std::to_string(b.dir) + " q " +
                       format_number(b.q),
                   "node in [0, N), dir in 1..18, q in (0, 1]");
}

// Calls fn(g, j0, j1) for the pieces [j0, j1) of particle group g that make up particle links
// [k0, k1) of the flat order (k counted from the first particle link).
template <class T>
template <class Fn>
void LatticeSolver<T>::for_particle_links(index_t k0, index_t k1, Fn&& fn) const {
  const index_t base = particle_offset_[0], groups = static_cast<index_t>(particle_links_.size());
  index_t g = std::upper_bound(particle_offset_.begin(), particle_offset_.end(), base + k0) -
              particle_offset_.begin() - 1;
  for (; g < groups && particle_offset_[g] < base + k1; ++g) {
    const index_t j0 = std::max(base + k0, particle_offset_[g]) - particle_offset_[g];
    const index_t j1 = std::min(base + k1, particle_offset_[g + 1]) - particle_offset_[g];
    if (j0 < j1) fn(g, j0, j1);
  }
}

// The fields a valid link leaves to the solver: x + e_d and x - e_d on the torus where the
// caller did not give them (decoded from the coordinates), and the second fluid node.
template <class T>
void LatticeSolver<T>::complete_particle_link(BoundaryLink& b) const {
  b.moment_node = b.moment_back = -1;
  if (b.partner >= 0 && b.minus >= 0) {  // given by the caller, inside the domain
    b.back = (!b.second_node || (has_solid_ && solid_[b.minus])) ? -1 : b.minus;
    return;
  }
  using detail::wrap;
  const index_t nx = n_[0], ny = n_[1];
  int c[3];
  coordinates(b.node, c);
  int fwd[3], bwd[3];
  bool back_outside = false;
  for (int a = 0; a < 3; ++a) {
    fwd[a] = wrap(c[a] + kE[b.dir][a], n_[a]);
    const int t = c[a] - kE[b.dir][a];
    back_outside = back_outside || beyond_linked_face(a, t);
    bwd[a] = wrap(t, n_[a]);
  }
  b.partner = fwd[0] + nx * (fwd[1] + ny * static_cast<index_t>(fwd[2]));
  b.minus = bwd[0] + nx * (bwd[1] + ny * static_cast<index_t>(bwd[2]));
  b.back = (!b.second_node || back_outside || solid_[b.minus]) ? -1 : b.minus;
}

template <class T>
void LatticeSolver<T>::set_link_groups(const std::vector<LinkGroup>& groups) {
  for (const LinkGroup& group : groups)
    for (const BoundaryLink& b : group.links)
      if (!valid_particle_link(b)) refuse_particle_link(b);
  particle_links_ = groups;
  commit_link_groups();
}

template <class T>
bool LatticeSolver<T>::prepare_particle_link(BoundaryLink& b) const {
  if (!valid_particle_link(b)) return false;
  complete_particle_link(b);
  // Kept until the next checked commit: the links of resting bodies are not prepared again.
  if (b.rule == LinkRule::kVelocityInterpolated &&
      !prepared_read_moments_.load(std::memory_order_relaxed))
    prepared_read_moments_.store(true, std::memory_order_relaxed);
  return true;
}

// The groups after the fixed links in one flat order.
template <class T>
void LatticeSolver<T>::lay_out_particle_groups() {
  const index_t groups = static_cast<index_t>(particle_links_.size());
  particle_offset_.assign(groups + 1, static_cast<index_t>(fixed_links_.size()));
  for (index_t g = 0; g < groups; ++g)
    particle_offset_[g + 1] =
        particle_offset_[g] + static_cast<index_t>(particle_links_[g].links.size());
}

// The per-step tables of the committed links: moments for the velocity_interpolated rule, and
// the momentum and torque per group.
template <class T>
void LatticeSolver<T>::finish_commit(bool reads_moments) {
  const index_t groups = static_cast<index_t>(particle_links_.size());
  moment_nodes_.clear();
  if (reads_moments) index_moment_nodes();
  particle_exact_.assign(groups, {});
  particle_momentum_from_exact();  // zero
}

template <class T>
void LatticeSolver<T>::commit_prepared_link_groups() {
  lay_out_particle_groups();
  finish_commit(prepared_read_moments_.load(std::memory_order_relaxed));
}

// Checks every particle link (in parallel, then the first bad one is named from the calling
// thread), completes it, and lays the groups out after the fixed links in one flat order.
template <class T>
void LatticeSolver<T>::commit_link_groups() {
  lay_out_particle_groups();
  const index_t count = particle_offset_.back() - particle_offset_[0];
  prepared_read_moments_ = false;  // set again by the links prepared now
  std::atomic<bool> any_bad{false};
  detail::chunks(count, count < detail::kSerialLinks, [&](index_t k0, index_t k1) {
    bool bad = false;
    for_particle_links(k0, k1, [&](index_t g, index_t j0, index_t j1) {
      for (index_t j = j0; j < j1 && !bad; ++j)
        bad = !prepare_particle_link(particle_links_[g].links[j]);
    });
    if (bad) any_bad = true;
  });
  if (any_bad) {
    BoundaryLink refused;
    for (const LinkGroup& group : particle_links_)
      for (const BoundaryLink& b : group.links)
        if (!valid_particle_link(b)) refused = b;
    particle_links_.clear();
    commit_link_groups();
    refuse_particle_link(refused);
  }
  finish_commit(prepared_read_moments_);
}

// The distinct nodes the velocity_interpolated links read (x and x - e_d), each given a row of
// node_moments_ (a per-node index, reset afterwards, so the cost is per link).
template <class T>
void LatticeSolver<T>::index_moment_nodes() {
  if (moment_row_.size() != static_cast<std::size_t>(nodes_)) moment_row_.assign(nodes_, -1);
  auto row = [&](index_t n) {
    if (n < 0) return std::int32_t{-1};
    if (moment_row_[n] < 0) {
      moment_row_[n] = static_cast<std::int32_t>(moment_nodes_.size());
      moment_nodes_.push_back(n);
    }
    return moment_row_[n];
  };
  for (LinkGroup& group : particle_links_)
    for (BoundaryLink& k : group.links) {
      if (k.rule != LinkRule::kVelocityInterpolated) continue;
      k.moment_node = row(k.node);
      k.moment_back = row(k.back);
    }
  for (const index_t n : moment_nodes_) moment_row_[n] = -1;
  node_moments_.resize(moment_nodes_.size());
}

// AA path: moves the stationary bounce-back links out of fixed_links_ into the compact copy
// lists (a link's full record is 80 bytes in double; the copy needs two slots and a key).
template <class T>
void LatticeSolver<T>::split_plain_links() {
  plain_own_.clear();
  plain_partner_.clear();
  plain_key_.clear();
  plain_counts_.fill(0);
  plain_momentum_.fill(Vec3::Zero());
  if (config_.streaming != Streaming::kFast) return;
  std::vector<Link> general;
  for (const Link& l : fixed_links_) {
    const bool plain = l.rule == LinkRule::kBounceBack && l.wall_velocity[0] == T(0) &&
                       l.wall_velocity[1] == T(0) && l.wall_velocity[2] == T(0) &&
                       l.group < detail::kFirstParticleGroup;
    if (!plain) {
      general.push_back(l);
      continue;
    }
    plain_own_.push_back(kOpp[l.dir] * stride_ + l.node);
    plain_partner_.push_back(l.dir * stride_ + l.partner);
    plain_key_.push_back(static_cast<std::uint8_t>(l.group * kQ + l.dir));
    ++plain_counts_[l.group * kQ + l.dir];
  }
  fixed_links_ = std::move(general);
  plain_values_.resize(plain_own_.size());
}

}  // namespace rwmi::lbm
