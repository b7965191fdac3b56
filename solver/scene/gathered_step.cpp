#include "solver/scene/gathered_step.hpp"

#include <cstring>

namespace rwmi::scene {

namespace {

// Rank 0: the whole field from every rank's interior (empty elsewhere).
template <class T>
std::vector<T> gather_field(const std::vector<T>& block, const Distribution& d) {
  const std::vector<T> mine = interior_box(block, d.layout);
  Bytes bytes(mine.size() * sizeof(T));
  std::memcpy(bytes.data(), mine.data(), bytes.size());
  const std::vector<Bytes> parts = d.comm->gather(bytes, 0);
  std::vector<T> whole;
  if (d.layout.rank != 0) return whole;
  const NodeGrid& g = d.whole;
  whole.assign(g.node_count(), T{});
  for (int r = 0; r < static_cast<int>(parts.size()); ++r) {
    const BlockLayout b = make_block_layout(g.n, g.periodic, d.layout.blocks, r);
    std::size_t offset = 0;
    for (int k = 0; k < b.count[2]; ++k)
      for (int j = 0; j < b.count[1]; ++j) {
        std::memcpy(whole.data() + g.linear_index(b.first[0], b.first[1] + j, b.first[2] + k),
                    parts[r].data() + offset, b.count[0] * sizeof(T));
        offset += b.count[0] * sizeof(T);
      }
  }
  return whole;
}

// Rank 0: every rank's particles, rank by rank.
SoluteParticles gather_particles(const SoluteParticles& mine, const Distribution& d) {
  Bytes bytes;
  for (std::size_t i = 0; i < mine.size(); ++i) append_particle(bytes, mine, i);
  SoluteParticles all;
  for (const Bytes& part : d.comm->gather(bytes, 0)) unpack_particles(part, all);
  return all;
}

}  // namespace

GatheredStep gather_step(Simulation& sim, const Distribution& d) {
  GatheredStep g;
  g.step = sim.step();
  g.time = sim.time();
  g.grid = d.whole;
  g.solutes = gather_particles(sim.solutes(), d);
  if (sim.scene().solute.enabled) g.concentration = gather_field(sim.concentration(), d);
  if (const FluidFields f = sim.fluid_fields(); f.density && f.velocity) {
    g.density = gather_field(*f.density, d);
    for (int a = 0; a < 3; ++a) g.velocity[a] = gather_field((*f.velocity)[a], d);
  }
  if (const std::vector<std::int32_t>* solid = sim.solid_map()) {
    g.solid = gather_field(*solid, d);
    g.fluid_mass_change = fluid_mass_change_kg(sim);  // a collective
  }
  g.bodies = &sim;
  return g;
}

}  // namespace rwmi::scene
