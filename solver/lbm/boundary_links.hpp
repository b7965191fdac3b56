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
//   velocity_interpolated  the paper's interpolated bounce-back (§2.4.3, Eqs. 23-25): the
//                    population leaving the departure point x_d = x + (2q - 1) e_d towards the
//                    wall, f_d^eq(rho_f, u_d) + f_d^neq(x) (non-equilibrium part extrapolated from
//                    x, Guo et al. 2002), bounced back with the moving-wall term
//                    -6 w rho_f e_d.u_w; u_d = u_d^*/3 + 2 u_d^**/3 interpolates u(x), u(x - e_d)
//                    and u_w. Halfway when the second fluid node is missing and q <= 1/2.
// Particle links (LinkGroup) report their momentum with the rest populations w_d subtracted
// from f_out and f_in (a body enclosed by fluid at rest density feels no force from its discrete
// link set), and their torque arm x_w - x_c gives the torque about the body centre.
#include <cstdint>
#include <vector>

#include "solver/common/parallel.hpp"
#include "solver/common/vec.hpp"

namespace rwmi::lbm {

enum class LinkRule : std::uint8_t {
  kBounceBack,
  kInterpolated,
  kAntiBounceBack,
  kVelocityInterpolated
};

struct BoundaryLink {  // fields ordered to pack (112 bytes): millions are built per second
  index_t node = 0;    // fluid node (linear index)
  double q = 0.5;      // wall distance along e_dir in units of |e_dir| (0, 1]
  Vec3 wall_velocity = Vec3::Zero();  // lattice units
  double wall_density = 1.0;          // anti-bounce-back only, lattice units
  Vec3 arm = Vec3::Zero();            // particle links: wall point minus body centre, lattice units
  // node + e_dir and node - e_dir, when the caller knows them and neither crosses a domain face
  // (-1: the solver computes them).
  index_t partner = -1, minus = -1;
  // Filled in by the solver when the links are committed: the second fluid node (node - e_dir,
  // or -1 where there is none) and, for velocity_interpolated links, the rows of the per-step
  // moments table it reads.
  index_t back = -1;
  std::int32_t moment_node = -1, moment_back = -1;
  int dir = 0;  // lattice direction from the node into the wall (1..18)
  LinkRule rule = LinkRule::kInterpolated;
  bool second_node = true;  // whether node - e_dir may serve as the second fluid node (the
                            // coupling clears it where that node is inside a body)
  // Whether its momentum counts towards its group's force and torque (false: the fluid node is
  // in a distributed block's halo; the rank that owns the node counts it).
  bool counted = true;
};
static_assert(sizeof(BoundaryLink) <= 112, "BoundaryLink grew: it is built per link per step");

// A set of links whose momentum exchange is reported together (one particle, one face).
struct LinkGroup {
  std::vector<BoundaryLink> links;
};

}  // namespace rwmi::lbm
