#pragma once
// Lattice-unit set-ups of the LBM reference cases (dx = dt = rho0 = 1), shared by the Pareto
// study's cases (lbm_reference_cases.hpp) and the LBM validation tests: header-only, so that a
// test that only needs these links nothing but rwmi::lbm.
#include <array>
#include <cmath>

#include "solver/lbm/lbm_solver.hpp"

namespace rwmi::pareto {

constexpr double kPi = 3.14159265358979323846;

// A configuration in lattice units with the given relaxation time (nu = (tau - 1/2) / 3).
inline lbm::LbmConfig lattice_config(std::array<int, 3> cells, double tau, lbm::Collision op,
                                     lbm::Precision precision = lbm::Precision::kDouble) {
  lbm::LbmConfig c;
  c.cells = cells;
  c.units = Units{1.0, 1.0, 1.0};
  c.viscosity = (tau - 0.5) / 3.0;
  c.collision = op;
  c.precision = precision;
  return c;
}

// Sets every node to the equilibrium of velocity u(i, j, k) at rho = 1.
template <class Field>
void set_velocity_field(lbm::LbmSolver& s, Field&& u) {
  const auto& n = s.config().cells;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) s.set_equilibrium(s.node_index(i, j, k), 1.0, u(i, j, k));
}

// Lattice velocity of node (i, j, k).
inline Vec3 velocity(const lbm::LbmSolver& s, int i, int j, int k) {
  double rho;
  Vec3 u;
  s.moments(s.node_index(i, j, k), rho, u);
  return u;
}

}  // namespace rwmi::pareto
