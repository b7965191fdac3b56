#pragma once
// Helpers shared by the lattice tests.
#include <algorithm>
#include <cmath>

#include "solver/lbm/d3q19.hpp"
#include "solver/lbm/lbm_solver.hpp"

namespace rwmi::lbm::testing {

// max over nodes and directions of |f_i(n) of a - f_i(n) of b| (lattices of the same size).
inline double largest_population_difference(const LbmSolver& a, const LbmSolver& b) {
  double worst = 0.0;
  for (index_t n = 0; n < a.node_count(); ++n)
    for (int i = 0; i < kQ; ++i)
      worst = std::max(worst, std::abs(a.population(i, n) - b.population(i, n)));
  return worst;
}

}  // namespace rwmi::lbm::testing
