#include "solver/scene/distribution.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"
#include "solver/io/vtk_writers.hpp"
#include "solver/rwm/solute_domain.hpp"

namespace rwmi::scene {

namespace {

// The halo layers of a scene's blocks: three with bodies in the lattice Boltzmann fluid (their
// moving boundary reads the halo after every step), else two (block_decomposition.hpp).
int halo_layers_for(const Scene& scene) {
  return scene.fluid.model == FlowModel::kLbm && scene.bodies.enabled ? kCoupledHaloLayers
                                                                      : kHaloLayers;
}

// The whole grid's cell of coordinate q on one axis, clamped to the grid.
int cell_index(double q, const NodeGrid& g, int a) {
  const double c = std::floor((q - g.lo[a]) / g.dx);
  return c < 0 ? 0 : (c >= g.n[a] ? g.n[a] - 1 : static_cast<int>(c));
}

std::array<int, 3> cell_of(const Vec3& p, const NodeGrid& g) {
  return {cell_index(p[0], g, 0), cell_index(p[1], g, 1), cell_index(p[2], g, 2)};
}

// A particle on the wire: its position and id.
struct WireParticle {
  double x, y, z;
  std::uint64_t id;
};

// The initial solute's share per node layer along each axis (marginals), from the sources:
// a box or band spreads its count uniformly over the layers it overlaps; a sphere is taken as
// its bounding box (an estimate); points and file positions fall in their own layer.
std::array<std::vector<double>, 3> solute_marginals(const Scene& scene, const NodeGrid& g) {
  std::array<std::vector<double>, 3> m;
  for (int a = 0; a < 3; ++a) m[a].assign(g.n[a], 0.0);
  if (!scene.solute.enabled) return m;
  auto layer_of = [&](double q, int a) { return cell_index(q, g, a); };
  auto spread = [&](const Vec3& lo, const Vec3& hi, double count) {
    for (int a = 0; a < 3; ++a) {
      const double length = hi[a] - lo[a];
      if (!(length > 0)) {
        m[a][layer_of(lo[a], a)] += count;
        continue;
      }
      for (int k = layer_of(lo[a], a); k <= layer_of(hi[a], a); ++k) {
        const double c0 = g.lo[a] + k * g.dx, c1 = c0 + g.dx;
        const double overlap = std::min(c1, hi[a]) - std::max(c0, lo[a]);
        if (overlap > 0) m[a][k] += count * overlap / length;
      }
    }
  };
  for (const SourceConfig& s : scene.solute.sources) {
    const auto count = static_cast<double>(s.count);
    switch (s.kind) {
      case SourceKind::kBox:
      case SourceKind::kBand:
        spread(s.min, s.max, count);
        break;
      case SourceKind::kSphere:
        spread(s.position - Vec3::Constant(s.radius), s.position + Vec3::Constant(s.radius), count);
        break;
      case SourceKind::kPoint:
        spread(s.position, s.position, count);
        break;
      case SourceKind::kFile:
        for (const Vec3& p : s.positions) spread(p, p, 1.0);
        break;
    }
  }
  return m;
}

// The split with the least work on the busiest rank (distribution.hpp, choose_blocks_for).
std::array<int, 3> choose_weighted_blocks(const Scene& scene, const NodeGrid& g, int ranks) {
  const std::array<int, 3>& n = g.n;
  const auto marginals = solute_marginals(scene, g);
  const bool lbm = scene.fluid.model == FlowModel::kLbm;
  const double node_s = lbm ? kNodeUpdateSeconds : 0.0;
  const double particle_s = kParticleWalkSeconds / static_cast<double>(scene.numerics.solute_every);
  std::array<int, 3> best = {0, 0, 0};
  double best_cost = std::numeric_limits<double>::infinity();
  const int layers = halo_layers_for(scene);
  // kHaloNodeSeconds is two layers every second step, one a step; the coupled exchange moves
  // `layers` every step.
  const double halo_s = kHaloNodeSeconds * (layers == kCoupledHaloLayers ? layers : 1.0);
  for (const std::array<int, 3>& p : block_candidates(ranks, n, layers)) {
    // The share of each block along each axis, then the busiest block (the solute taken as
    // separable: exact for boxes and bands).
    std::array<std::vector<double>, 3> share;
    std::array<std::vector<int>, 3> width;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < p[a]; ++b) {
        const int k0 = block_start(b, n[a], p[a]), k1 = block_start(b + 1, n[a], p[a]);
        double s = 0;
        for (int k = k0; k < k1; ++k) s += marginals[a][k];
        share[a].push_back(s);
        width[a].push_back(k1 - k0);
      }
    double total = 0;
    for (double s : share[0]) total += s;
    double busiest = 0;
    for (int bz = 0; bz < p[2]; ++bz)
      for (int by = 0; by < p[1]; ++by)
        for (int bx = 0; bx < p[0]; ++bx) {
          const double nodes = static_cast<double>(width[0][bx]) * width[1][by] * width[2][bz];
          const double particles = total > 0 ? total * (share[0][bx] / total) *
                                                   (share[1][by] / total) * (share[2][bz] / total)
                                             : 0.0;
          busiest = std::max(busiest, nodes * node_s + particles * particle_s);
        }
    // The exchange, and a tie-break by the halo surface for scenes without a lattice.
    const double surface = halo_surface(p, n, g.periodic);
    const double cost = busiest + surface * (lbm ? halo_s : 1e-15);
    if (cost < best_cost * (1 - 1e-9)) {
      best_cost = cost;
      best = p;
    }
  }
  if (best[0] == 0)  // names the error
    return choose_blocks(ranks, n, g.periodic, "mpirun -np", layers);
  return best;
}

}  // namespace

void append_particle(Bytes& out, const SoluteParticles& p, std::size_t i) {
  const WireParticle w{p.x[i], p.y[i], p.z[i], p.id[i]};
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(&w);
  out.insert(out.end(), bytes, bytes + sizeof w);
}

void unpack_particles(const Bytes& in, SoluteParticles& p) {
  for (std::size_t k = 0; k < in.size() / sizeof(WireParticle); ++k) {
    WireParticle w;
    std::memcpy(&w, in.data() + k * sizeof w, sizeof w);
    p.push_back(Vec3(w.x, w.y, w.z), w.id);
  }
}

std::array<int, 3> choose_blocks_for(const Scene& scene, int ranks) {
  return choose_weighted_blocks(scene, whole_node_grid(scene), ranks);
}

NodeGrid whole_node_grid(const Scene& scene) {
  return node_grid_for(scene.domain.solute_domain(), scene.domain.dx);
}

Distribution make_distribution(const Scene& scene, Communicator& comm) {
  Distribution d;
  d.comm = &comm;
  d.whole = whole_node_grid(scene);
  const int ranks = comm.size();
  const int layers = halo_layers_for(scene);
  const std::array<int, 3> cells = d.whole.n;
  std::array<int, 3> blocks = scene.numerics.blocks;
  if (blocks[0] == 0) {
    blocks = choose_weighted_blocks(scene, d.whole, ranks);
  } else {
    validate_blocks(blocks, ranks, cells, "numerics.blocks", layers);
  }
  d.layout = make_block_layout(cells, d.whole.periodic, blocks, comm.rank(), layers);
  return d;
}

NodeGrid block_grid(const Distribution& d) {
  NodeGrid g = d.whole;
  const BlockLayout& l = d.layout;
  for (int a = 0; a < 3; ++a) {
    if (!l.split(a)) continue;
    g.n[a] = l.extended()[a];
    g.first[a] = l.extended_first()[a];
    g.whole[a] = l.cells[a];
  }
  return g;
}

lbm::LbmConfig block_lattice(const lbm::LbmConfig& whole, const Distribution& d) {
  lbm::LbmConfig c = whole;
  const BlockLayout& l = d.layout;
  c.cells = l.extended();
  c.node_offset = l.extended_first();
  for (int a = 0; a < 3; ++a) {
    if (l.rank_lo[a] >= 0) c.faces[2 * a].kind = lbm::BoundaryKind::kBlock;
    if (l.rank_hi[a] >= 0) c.faces[2 * a + 1].kind = lbm::BoundaryKind::kBlock;
  }
  return c;
}

coupling::LatticeWindow lattice_window(const Distribution& d) {
  const BlockLayout& l = d.layout;
  coupling::LatticeWindow w;
  w.first = l.extended_first();
  w.whole_cells = l.cells;
  w.whole_periodic = d.whole.periodic;
  w.halo_lo = l.halo_lo;
  w.halo_hi = l.halo_hi;
  return w;
}

int owner_of(const Vec3& p, const Distribution& d) {
  return owner_rank(cell_of(p, d.whole), d.layout.cells, d.layout.blocks);
}

void keep_own_solutes(SoluteParticles& particles, SoluteLedger& ledger, const Distribution& d) {
  std::vector<bool> keep(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i)
    keep[i] = owner_of(particles.position(i), d) == d.layout.rank;
  particles.remove_if_not(keep);
  ledger = SoluteLedger{};
  ledger.record_injected(particles.size());
}

namespace {

// The block (per axis) holding the cell of p.
std::array<int, 3> block_coords(const Vec3& p, const Distribution& d) {
  const std::array<int, 3> c = cell_of(p, d.whole);
  const BlockLayout& l = d.layout;
  return {block_of(c[0], l.cells[0], l.blocks[0]), block_of(c[1], l.cells[1], l.blocks[1]),
          block_of(c[2], l.cells[2], l.blocks[2])};
}

// How many blocks away along `axis` (across a periodic seam the short way round).
int block_offset(int to, int from, int blocks, bool periodic) {
  int s = to - from;
  if (periodic && blocks > 2) {
    if (s > blocks / 2) s -= blocks;
    if (s < -(blocks / 2)) s += blocks;
  }
  return s;
}

// Where particle p goes: 0 it stays (its cell is in this rank's block on every split axis), 1 a
// neighbouring block, 2 farther (beyond the next block on some axis). Only the split axes are
// looked at, and a staying particle costs one floor per split axis.
std::uint8_t destination_class(const Vec3& p, const Distribution& d) {
  const BlockLayout& l = d.layout;
  std::uint8_t cls = 0;
  for (int a = 0; a < 3; ++a) {
    if (!l.split(a)) continue;
    const int c = cell_index(p[a], d.whole, a);
    if (c >= l.first[a] && c < l.first[a] + l.count[a]) continue;
    const int s = block_offset(block_of(c, l.cells[a], l.blocks[a]), l.coords[a], l.blocks[a],
                               d.whole.periodic[a]);
    cls = std::max<std::uint8_t>(cls, std::abs(s) > 1 ? 2 : 1);
  }
  return cls;
}

// Everything to its owner at once (MPI_Alltoallv): when some particle moved beyond the next
// block, which a solute step does only with a velocity near the lattice's own speed.
void migrate_to_owners(SoluteParticles& movers, SoluteParticles& particles, const Distribution& d) {
  std::vector<Bytes> out(d.comm->size());
  for (std::size_t i = 0; i < movers.size(); ++i)
    append_particle(out[owner_of(movers.position(i), d)], movers, i);
  const std::vector<Bytes> in = d.comm->exchange(out);
  for (const Bytes& b : in) unpack_particles(b, particles);
}

// One axis after the other, to the neighbour across each side (two messages each way: the
// count, then the particles): a particle that moved diagonally reaches its block through the
// later axes, as the lattice's halos do. `movers` holds those that left this block.
void migrate_to_neighbours(SoluteParticles& movers, SoluteParticles& particles,
                           const Distribution& d) {
  const BlockLayout& l = d.layout;
  for (int a = 0; a < 3; ++a) {
    if (!l.split(a)) continue;
    Bytes out[2];  // to the lower, the higher neighbour
    std::vector<bool> keep(movers.size(), true);
    for (std::size_t i = 0; i < movers.size(); ++i) {
      const int s = block_offset(block_coords(movers.position(i), d)[a], l.coords[a], l.blocks[a],
                                 d.whole.periodic[a]);
      if (s == 0) continue;
      append_particle(out[s < 0 ? 0 : 1], movers, i);
      keep[i] = false;
    }
    movers.remove_if_not(keep);
    for (int side = 0; side < 2; ++side) {
      const int dest = l.send_to(a, side), source = l.receive_from(a, side);
      std::uint64_t count = out[side].size(), incoming = 0;
      d.comm->sendrecv(&count, dest >= 0 ? sizeof count : 0, dest, &incoming,
                       source >= 0 ? sizeof incoming : 0, source, 100 + 2 * a + side);
      Bytes in(source >= 0 ? incoming : 0);
      d.comm->sendrecv(out[side].data(), dest >= 0 ? out[side].size() : 0, dest, in.data(),
                       in.size(), source, 200 + 2 * a + side);
      unpack_particles(in, movers);  // on, if it must cross a later axis too
    }
  }
  for (std::size_t i = 0; i < movers.size(); ++i)
    particles.push_back(movers.position(i), movers.id[i]);
}

}  // namespace

Migration migrate_solutes(SoluteParticles& particles, SoluteLedger& ledger, const Distribution& d) {
  // One parallel pass classifies every particle; the few that leave are taken out.
  const std::size_t before = particles.size();
  const auto n = static_cast<index_t>(particles.size());
  std::vector<std::uint8_t> cls(particles.size());
  for_each_particle(n, [&](index_t i) { cls[i] = destination_class(particles.position(i), d); });
  SoluteParticles movers;
  std::vector<bool> keep(particles.size(), true);
  double far = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (cls[i] == 0) continue;
    far = std::max(far, cls[i] == 2 ? 1.0 : 0.0);
    movers.push_back(particles.position(i), particles.id[i]);
    keep[i] = false;
  }
  if (!movers.empty()) particles.remove_if_not(keep);
  d.comm->max(&far, 1);  // every rank takes the same path
  const std::size_t leaving = movers.size();
  if (far > 0)
    migrate_to_owners(movers, particles, d);
  else
    migrate_to_neighbours(movers, particles, d);
  // Transfers: what left goes off this rank's books, what came goes on them (the count moves
  // with the particles, so each rank balances and the sums over the ranks are one rank's).
  const auto gained =
      static_cast<std::int64_t>(particles.size()) - static_cast<std::int64_t>(before);
  ledger.injected = static_cast<std::uint64_t>(static_cast<std::int64_t>(ledger.injected) + gained);
  ledger.present = static_cast<std::uint64_t>(static_cast<std::int64_t>(ledger.present) + gained);
  return {leaving, far > 0};
}

std::vector<std::int64_t> select_subsample_over_ranks(const SoluteParticles& particles,
                                                      std::int64_t k, Communicator& comm) {
  const auto count = static_cast<std::int64_t>(particles.size());
  const std::vector<io::index_t> mine = io::select_subsample(particles.id.data(), count, k);
  Bytes hashes(mine.size() * sizeof(std::uint64_t));
  for (std::size_t i = 0; i < mine.size(); ++i) {
    const std::uint64_t h = io::subsample_hash(particles.id[mine[i]]);
    std::memcpy(hashes.data() + i * sizeof h, &h, sizeof h);
  }
  // Rank 0: the k-th smallest of all (every hash when there are fewer than k in all).
  const std::vector<Bytes> all = comm.gather(hashes, 0);
  std::vector<Bytes> reply(comm.size());
  if (comm.rank() == 0) {
    std::vector<std::uint64_t> pooled;
    for (const Bytes& b : all)
      for (std::size_t i = 0; i < b.size() / sizeof(std::uint64_t); ++i) {
        std::uint64_t h;
        std::memcpy(&h, b.data() + i * sizeof h, sizeof h);
        pooled.push_back(h);
      }
    std::uint64_t threshold = ~std::uint64_t{0};
    if (static_cast<std::int64_t>(pooled.size()) > k) {
      std::nth_element(pooled.begin(), pooled.begin() + (k - 1), pooled.end());
      threshold = pooled[static_cast<std::size_t>(k - 1)];
    }
    for (Bytes& r : reply) {
      r.resize(sizeof threshold);
      std::memcpy(r.data(), &threshold, sizeof threshold);
    }
  }
  const std::vector<Bytes> got = comm.exchange(reply);
  std::uint64_t threshold = 0;
  std::memcpy(&threshold, got[0].data(), sizeof threshold);
  std::vector<std::int64_t> chosen;
  for (const io::index_t i : mine)  // the global k smallest are among each rank's own k smallest
    if (io::subsample_hash(particles.id[i]) <= threshold) chosen.push_back(i);
  return chosen;
}

SoluteLedger summed_ledger(const SoluteLedger& mine, Communicator& comm) {
  // Counts below 2^53: exact as doubles.
  std::array<double, 10> all = {static_cast<double>(mine.injected),
                                static_cast<double>(mine.present),
                                static_cast<double>(mine.removed)};
  all[3] = mine.underflow ? 1.0 : 0.0;
  for (int f = 0; f < 6; ++f) all[4 + f] = static_cast<double>(mine.left[f]);
  comm.sum(all.data(), static_cast<int>(all.size()));
  SoluteLedger sum;
  sum.injected = static_cast<std::uint64_t>(all[0]);
  sum.present = static_cast<std::uint64_t>(all[1]);
  sum.removed = static_cast<std::uint64_t>(all[2]);
  sum.underflow = all[3] > 0;
  for (int f = 0; f < 6; ++f) sum.left[f] = static_cast<std::uint64_t>(all[4 + f]);
  return sum;
}

double sum_over_ranks(double value, Communicator& comm) {
  comm.sum(&value, 1);
  return value;
}

void sum_counts_over_ranks(std::initializer_list<std::uint64_t*> counts, Communicator& comm) {
  std::vector<std::int64_t> v;
  for (const std::uint64_t* c : counts) v.push_back(static_cast<std::int64_t>(*c));
  comm.sum(v.data(), static_cast<int>(v.size()));
  std::size_t k = 0;
  for (std::uint64_t* c : counts) *c = static_cast<std::uint64_t>(v[k++]);
}

coupling::SoluteBodyStats summed_solute_body_stats(const coupling::SoluteBodyStats& mine,
                                                   Communicator& comm) {
  coupling::SoluteBodyStats s = mine;
  sum_counts_over_ranks(
      {&s.inside_inside, &s.inside_outside, &s.outside_inside, &s.returned_to_start,
       &s.removed_at_start, &s.refill_fallbacks, &s.left, &s.bisection_iterations},
      comm);
  double longest = s.bisection_max;
  comm.max(&longest, 1);
  s.bisection_max = static_cast<int>(longest);
  return s;
}

}  // namespace rwmi::scene
