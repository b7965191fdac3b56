#include "solver/scene/gathered_step.hpp"

#include <cstring>

namespace rwmi::scene {

namespace {

// This rank's interior nodes of a block field, as bytes.
Bytes interior_bytes(const std::vector<double>& block, const BlockLayout& l) {
  const std::array<int, 3> e = l.extended();
  Bytes out;
  out.reserve(static_cast<std::size_t>(l.count[0]) * l.count[1] * l.count[2] * sizeof(double));
  for (int k = l.halo_lo[2]; k < l.halo_lo[2] + l.count[2]; ++k)
    for (int j = l.halo_lo[1]; j < l.halo_lo[1] + l.count[1]; ++j) {
      const std::size_t row =
          static_cast<std::size_t>(e[0]) * (j + static_cast<std::size_t>(e[1]) * k) + l.halo_lo[0];
      const auto* first = reinterpret_cast<const std::uint8_t*>(block.data() + row);
      out.insert(out.end(), first, first + l.count[0] * sizeof(double));
    }
  return out;
}

// Rank 0: the whole field from every rank's interior (empty elsewhere).
std::vector<double> gather_field(const std::vector<double>& block, const Distribution& d) {
  const std::vector<Bytes> parts = d.comm->gather(interior_bytes(block, d.layout), 0);
  std::vector<double> whole;
  if (d.layout.rank != 0) return whole;
  const NodeGrid& g = d.whole;
  whole.assign(g.node_count(), 0.0);
  for (int r = 0; r < static_cast<int>(parts.size()); ++r) {
    const BlockLayout b = make_block_layout(g.n, g.periodic, d.layout.blocks, r);
    std::size_t offset = 0;
    for (int k = 0; k < b.count[2]; ++k)
      for (int j = 0; j < b.count[1]; ++j) {
        std::memcpy(whole.data() + g.linear_index(b.first[0], b.first[1] + j, b.first[2] + k),
                    parts[r].data() + offset, b.count[0] * sizeof(double));
        offset += b.count[0] * sizeof(double);
      }
  }
  return whole;
}

// Rank 0: every rank's particles, rank by rank.
SoluteParticles gather_particles(const SoluteParticles& mine, const Distribution& d) {
  struct Wire {
    double x, y, z;
    std::uint64_t id;
  };
  Bytes bytes(mine.size() * sizeof(Wire));
  for (std::size_t i = 0; i < mine.size(); ++i) {
    const Wire w{mine.x[i], mine.y[i], mine.z[i], mine.id[i]};
    std::memcpy(bytes.data() + i * sizeof w, &w, sizeof w);
  }
  const std::vector<Bytes> parts = d.comm->gather(bytes, 0);
  SoluteParticles all;
  for (const Bytes& p : parts)
    for (std::size_t i = 0; i < p.size() / sizeof(Wire); ++i) {
      Wire w;
      std::memcpy(&w, p.data() + i * sizeof w, sizeof w);
      all.push_back(Vec3(w.x, w.y, w.z), w.id);
    }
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
  return g;
}

}  // namespace rwmi::scene
