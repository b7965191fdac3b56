// LatticeSolver<double>: all members, one translation unit per precision (the kernels are many
// template instantiations).
#include "solver/lbm/lattice_checkpoint_impl.hpp"
#include "solver/lbm/lattice_kernels_impl.hpp"
#include "solver/lbm/lattice_link_rules_impl.hpp"
#include "solver/lbm/lattice_links_impl.hpp"
#include "solver/lbm/lattice_state_impl.hpp"

namespace rwmi::lbm {
template class LatticeSolver<double>;
}  // namespace rwmi::lbm
