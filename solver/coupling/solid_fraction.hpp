#pragma once
// Solid occupation fraction ε_n of the lattice node cells (paper §2.4.1, the ε_n next to
// Eq. 16) and the "fluid" concentration volume of solute.concentration_volume:
//   "cell":  C = m_s n_s / δx³                 (Eq. 16 as written)
//   "fluid": C = m_s n_s / ((1 − ε_n) δx³)     (per unit fluid volume of the cell)
// ε_n is the fraction of node n's cell [x_n − δx/2, x_n + δx/2]³ inside any body (f > 1),
// estimated by the midpoint rule on s³ sub-cells. Only the cells that a body's bounding sphere
// touches are sampled, so the cost grows with the bodies' volume, not with the lattice size.
// Overlapping bodies are counted once per sample point; periodic axes wrap the cells.
#include <vector>

#include "solver/coupling/solute_particle.hpp"
#include "solver/rwm/node_grid.hpp"
#include "solver/shape/metaball.hpp"

namespace rwmi::coupling {

// Error of the estimate: a sub-cell of side h = δx / s is misclassified only if the surface cuts
// it, so |Σ_n ε_n δx³ − V_solid| <= the volume within √3 h / 2 of the bodies' surfaces.
inline constexpr int kDefaultSolidSamples = 4;

// eps is resized to grid.node_count() and overwritten (0 where no body reaches). `shapes` are in
// the shape-file frame, `poses` map them to the world. samples_per_axis = s >= 1.
void solid_fraction(const std::vector<Metaball>& shapes, const BodyPoses& poses,
                    const NodeGrid& grid, std::vector<double>& eps,
                    int samples_per_axis = kDefaultSolidSamples);

// "fluid" volume: C_n ← C_n / (1 − ε_n); cells with ε_n >= 1 − 1e-12 (no fluid) get C_n = 0.
// Both vectors have one entry per node.
void apply_fluid_volume(std::vector<double>& concentration, const std::vector<double>& eps);

}  // namespace rwmi::coupling
