#pragma once
// Helpers shared by the LBM validation tests (lattice units throughout: dx = dt = rho0 = 1).
#include <cmath>
#include <memory>

#include "solver/lbm/lbm_solver.hpp"

namespace rwmi::lbm::validation {

constexpr double kPi = 3.14159265358979323846;

// A configuration in lattice units with the given relaxation time.
inline LbmConfig lattice_config(std::array<int, 3> cells, double tau, Collision op,
                                Precision precision = Precision::kDouble) {
  LbmConfig c;
  c.cells = cells;
  c.units = Units{1.0, 1.0, 1.0};
  c.viscosity = (tau - 0.5) / 3.0;
  c.collision = op;
  c.precision = precision;
  return c;
}

// Sets every node to the equilibrium of velocity u(i, j, k) at rho = 1.
template <class Field>
void set_velocity_field(LbmSolver& s, Field&& u) {
  const auto& n = s.config().cells;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) s.set_equilibrium(s.node_index(i, j, k), 1.0, u(i, j, k));
}

inline Vec3 velocity(const LbmSolver& s, int i, int j, int k) {
  double rho;
  Vec3 u;
  s.moments(s.node_index(i, j, k), rho, u);
  return u;
}

}  // namespace rwmi::lbm::validation
