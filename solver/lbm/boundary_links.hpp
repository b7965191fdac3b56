#pragma once
// Link-wise boundary conditions. A link joins a fluid node to a wall crossed by the lattice
// direction `dir` (pointing from the fluid node into the wall; the wall lies at node + q e_dir).
// Each step the solver replaces the population that would have streamed in from the wall,
// f_opp(dir)(node, t+1), by the link rule, and records the momentum exchanged through the link
// (Galilean-invariant momentum exchange, Wen et al. 2014):
//   dp = (e_d - u_w) f_d^* + (e_d + u_w) f_opp(d)(t+1)      [lattice momentum per step]
// Rules (lattice units, rho0 = 1, w = w_dir, f^* post-collision):
//   bounce_back      f_in = f_d^*(x) - 6 w e_d.u_w                     (halfway, q ignored)
//   interpolated     Bouzidi et al. 2001 linear interpolation in q, moving wall as in
//                    Lallemand & Luo 2003; halfway when the second fluid node is missing
//   anti_bounce_back f_in = -f_d^*(x) + 2 w rho_w (1 + 4.5 (e.u)^2 - 1.5 u^2), u = u(x)
#include <cstdint>
#include <vector>

#include "solver/common/parallel.hpp"
#include "solver/common/vec.hpp"

namespace rwmi::lbm {

enum class LinkRule : std::uint8_t { kBounceBack, kInterpolated, kAntiBounceBack };

struct BoundaryLink {
  index_t node = 0;                   // fluid node (linear index)
  int dir = 0;                        // lattice direction from the node into the wall (1..18)
  double q = 0.5;                     // wall distance along e_dir in units of |e_dir| (0, 1]
  Vec3 wall_velocity = Vec3::Zero();  // lattice units
  LinkRule rule = LinkRule::kInterpolated;
  double wall_density = 1.0;  // anti-bounce-back only, lattice units
};

// A set of links whose momentum exchange is reported together (one particle, one face).
struct LinkGroup {
  std::vector<BoundaryLink> links;
};

}  // namespace rwmi::lbm
