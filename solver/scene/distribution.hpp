#pragma once
// A scene on several ranks (DESIGN.md, "Beyond one machine"; `mpirun -np N rwmi run SCENE`):
// the lattice is split into a Cartesian grid of blocks, one per rank, each with halo layers on
// the sides it shares with another block (solver/common/block_decomposition.hpp): two, or three
// with bodies in the fluid. A rank owns:
//   - its block of the lattice Boltzmann fluid, a lattice of the block's nodes with its halos
//     whose shared sides are faces of kind kBlock (no links); the halos are refreshed before
//     every AA pair of steps, or before every step with bodies in the fluid (their refill reads
//     the halo) (LbmSolver::set_population_exchange), so the interior evolves bit for bit as on
//     one rank;
//   - the solute particles in its block's cells. Each is moved as on one rank (its random
//     numbers are keyed by its id and the step; the trilinear stencil is the whole grid's,
//     shifted into the block), then handed to the rank of its new cell with its id.
// The bodies are replicated: every rank moves every body, maps it onto its own lattice
// (lattice_window) and counts the links of its own nodes; the forces are exact sums over the
// ranks (LbmSolver::reduce_link_momentum), so every rank's DEM moves every body to the same bits.
// A cloud-in-cell binning's deposits beyond a block are summed onto their owners
// (HaloExchange::accumulate); a subsampled solute cloud is chosen among all ranks' particles.
// Snapshots and the section 3.2 / 4 observers run on rank 0 from the gathered step
// (gathered_step.hpp).
#include <array>
#include <initializer_list>
#include <memory>

#include "solver/common/block_decomposition.hpp"
#include "solver/common/communicator.hpp"
#include "solver/common/halo_exchange.hpp"
#include "solver/coupling/fluid_particle.hpp"
#include "solver/coupling/solute_particle.hpp"
#include "solver/lbm/lbm_config.hpp"
#include "solver/rwm/node_grid.hpp"
#include "solver/rwm/solute_ledger.hpp"
#include "solver/rwm/solute_particles.hpp"
#include "solver/scene/scene.hpp"

namespace rwmi::scene {

// What a rank spent on the distribution so far.
struct DistributionStats {
  double halo_exchange_s = 0.0;  // the lattice's halo exchanges (inside the fluid stage)
  double halo_bytes = 0.0;       // bytes this rank sent in them
  long long halo_exchanges = 0;
  double migration_s = 0.0;  // handing solute to other ranks (inside the solute stage)
  double migrated = 0.0;     // solute particles this rank sent
  long long all_to_all = 0;  // hand-overs that took the all-to-all fallback
};

struct Distribution {
  Communicator* comm = nullptr;
  BlockLayout layout;
  NodeGrid whole;  // the whole lattice's node grid
  // Bodies in the lattice Boltzmann fluid: kCoupledHaloLayers layers, exchanged before every
  // step (else kHaloLayers before every AA pair).
  bool exchange_every_step() const { return layout.layers == kCoupledHaloLayers; }
};

// The decomposition of `scene` over comm.size() ranks (numerics.blocks, or chosen).
Distribution make_distribution(const Scene& scene, Communicator& comm);

// The split chosen when numerics.blocks is absent: among block_candidates, the one whose
// busiest block has the least work -- its nodes times kNodeUpdateSeconds (with a lattice)
// plus its initial solute times kParticleWalkSeconds / solute_every -- plus the halo exchange
// (kHaloNodeSeconds per halo node per step). The solute per block comes from the sources
// (solute_marginals in distribution.cpp). The constants are this machine's one-core figures
// (docs/distributed.md); only their ratios matter. Without solute it is the smallest halo of
// choose_blocks, up to uneven block sizes.
inline constexpr double kNodeUpdateSeconds = 17e-9;
inline constexpr double kParticleWalkSeconds = 50e-9;             // per particle per walk step
inline constexpr double kHaloNodeSeconds = 2 * 19 * 4 / 2 / 4e9;  // 2 layers, every 2nd step
std::array<int, 3> choose_blocks_for(const Scene& scene, int ranks);
// The whole scene's node grid (the lattice's, or the solute's binning grid).
NodeGrid whole_node_grid(const Scene& scene);

// This rank's block of the node grid, with its halos (NodeGrid::first, whole).
NodeGrid block_grid(const Distribution& d);
// This rank's block of the lattice: its nodes with halos, kBlock faces on the shared sides.
lbm::LbmConfig block_lattice(const lbm::LbmConfig& whole, const Distribution& d);

// This rank's lattice as a window of the whole for the fluid-particle coupling.
coupling::LatticeWindow lattice_window(const Distribution& d);

// The rank whose block holds the cell of position p (positions already inside the domain).
int owner_of(const Vec3& p, const Distribution& d);
// Keeps the particles of this rank's cells (after every rank injected the same sources), and
// books them as this rank's injected particles.
void keep_own_solutes(SoluteParticles& particles, SoluteLedger& ledger, const Distribution& d);
// Sends every particle that left this rank's block to the rank of its cell, with its id, and
// receives those that entered; the ledger books them as transfers (injected and present move
// with the particle, so each rank balances and the sums over the ranks are those of one rank).
// Normally to the neighbours only, one axis after the other (12 messages); when a particle
// moved beyond the next block on some rank (one max-reduction tells), to every owner at once.
struct Migration {
  std::size_t sent = 0;     // particles that left this rank's block
  bool all_to_all = false;  // the fallback was taken
};
Migration migrate_solutes(SoluteParticles& particles, SoluteLedger& ledger, const Distribution& d);

// A solute particle on the wire: appended to `out` as its position and id (32 bytes), and every
// particle in `in` appended to `p`.
void append_particle(Bytes& out, const SoluteParticles& p, std::size_t i);
void unpack_particles(const Bytes& in, SoluteParticles& p);

// The nodes of a field on this rank's extended block from its first interior node on: the
// interior and `extra` more layers above it per axis (an output piece's shared layer), x
// fastest.
template <class T>
std::vector<T> interior_box(const std::vector<T>& block, const BlockLayout& l,
                            const std::array<int, 3>& extra = {0, 0, 0}) {
  const std::array<int, 3> e = l.extended();
  const std::array<int, 3> n = {l.count[0] + extra[0], l.count[1] + extra[1],
                                l.count[2] + extra[2]};
  std::vector<T> out;
  out.reserve(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  for (int k = l.halo_lo[2]; k < l.halo_lo[2] + n[2]; ++k)
    for (int j = l.halo_lo[1]; j < l.halo_lo[1] + n[1]; ++j) {
      const auto row =
          block.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(e[0]) *
                                                          (j + static_cast<std::size_t>(e[1]) * k) +
                                                      l.halo_lo[0]);
      out.insert(out.end(), row, row + n[0]);
    }
  return out;
}

// output.particles.subsample = k > 0 on several ranks: the indices of this rank's particles
// among the k whose ids have the smallest subsample_hash over all ranks -- the same particles
// as on one rank (solver/io/vtk_writers.hpp). Each rank sends rank 0 its own k smallest
// hashes, rank 0 sends back the k-th smallest of all.
std::vector<std::int64_t> select_subsample_over_ranks(const SoluteParticles& particles,
                                                      std::int64_t k, Communicator& comm);

// The ledger of the whole run: every count summed over the ranks (in rank order).
SoluteLedger summed_ledger(const SoluteLedger& mine, Communicator& comm);
double sum_over_ranks(double value, Communicator& comm);
// Each count replaced by its sum over the ranks (exact: as 64-bit integers).
void sum_counts_over_ranks(std::initializer_list<std::uint64_t*> counts, Communicator& comm);
// The solute-body counts of the whole run: summed over the ranks, the longest bisection the
// longest of all.
coupling::SoluteBodyStats summed_solute_body_stats(const coupling::SoluteBodyStats& mine,
                                                   Communicator& comm);

}  // namespace rwmi::scene
