#pragma once
// Concentration on lattice nodes, paper Eq. 16: C = m_s n_s / dx^3, where n_s counts the solute
// particles attributed to the node. Nearest-node binning (the paper's) gives each particle to
// the node of the cell that contains it; cloud-in-cell spreads it trilinearly over the 8
// surrounding nodes. Both conserve the total mass: periodic axes wrap the weights across the
// seam, non-periodic axes fold the weight that would fall outside back onto the outermost node
// (the same clamping as the velocity interpolation).
#include <cstdint>
#include <vector>

#include "solver/rwm/node_grid.hpp"
#include "solver/rwm/solute_particles.hpp"

namespace rwmi {

enum class Binning { kNearestNode, kCloudInCell };

// out is resized to grid.node_count() and overwritten (kg/m^3 when mass_per_particle is in kg).
void bin_concentration(const SoluteParticles& particles, double mass_per_particle,
                       const NodeGrid& grid, Binning binning, std::vector<double>& out);

// Particle counts per node (nearest node), exact integers.
void count_per_node(const SoluteParticles& particles, const NodeGrid& grid,
                    std::vector<std::uint32_t>& out);

}  // namespace rwmi
