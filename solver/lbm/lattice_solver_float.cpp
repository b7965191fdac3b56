#include "solver/lbm/lattice_solver_impl.hpp"

namespace rwmi::lbm {
template class LatticeSolver<float>;
}  // namespace rwmi::lbm
