#include "solver/common/block_decomposition.hpp"

#include <limits>

#include "solver/common/error.hpp"

namespace rwmi {

int block_start(int b, int cells, int blocks) {
  return static_cast<int>(static_cast<std::int64_t>(b) * cells / blocks);
}

// Halo nodes exchanged per layer: each internal cut (and each periodic seam of a split axis)
// costs the area of its face, both ways.
double halo_surface(const std::array<int, 3>& p, const std::array<int, 3>& n,
                    const std::array<bool, 3>& periodic) {
  double s = 0.0;
  for (int a = 0; a < 3; ++a) {
    if (p[a] == 1) continue;
    const int cuts = periodic[a] ? p[a] : p[a] - 1;
    const double area = static_cast<double>(n[(a + 1) % 3]) * n[(a + 2) % 3];
    s += 2.0 * cuts * area;
  }
  return s;
}

namespace {

std::string triple(const std::array<int, 3>& v, const char* sep = " x ") {
  return std::to_string(v[0]) + sep + std::to_string(v[1]) + sep + std::to_string(v[2]);
}

}  // namespace

int block_of(int i, int cells, int blocks) {
  int b = static_cast<int>(static_cast<std::int64_t>(i) * blocks / cells);
  while (b > 0 && block_start(b, cells, blocks) > i) --b;
  while (b + 1 < blocks && block_start(b + 1, cells, blocks) <= i) ++b;
  return b;
}

int owner_rank(const std::array<int, 3>& node, const std::array<int, 3>& cells,
               const std::array<int, 3>& blocks) {
  const int bx = block_of(node[0], cells[0], blocks[0]);
  const int by = block_of(node[1], cells[1], blocks[1]);
  const int bz = block_of(node[2], cells[2], blocks[2]);
  return bx + blocks[0] * (by + blocks[1] * bz);
}

void validate_blocks(const std::array<int, 3>& blocks, int ranks, const std::array<int, 3>& cells,
                     const std::string& key, int layers) {
  const int min_nodes = min_block_nodes(layers);
  for (int a = 0; a < 3; ++a)
    if (blocks[a] < 1)
      throw InputError(key, "[" + triple(blocks, ", ") + "]", "positive blocks per axis");
  if (static_cast<std::int64_t>(blocks[0]) * blocks[1] * blocks[2] != ranks)
    throw InputError(key, "[" + triple(blocks, ", ") + "]",
                     "blocks whose product is the number of ranks, " + std::to_string(ranks));
  for (int a = 0; a < 3; ++a)
    if (blocks[a] > 1 && cells[a] / blocks[a] < min_nodes)
      throw InputError(key, "[" + triple(blocks, ", ") + "]",
                       "at least " + std::to_string(min_nodes) + " nodes per block on axis " +
                           std::string(1, "xyz"[a]) + " (" + std::to_string(cells[a]) + " nodes)");
}

std::vector<std::array<int, 3>> block_candidates(int ranks, const std::array<int, 3>& cells,
                                                 int layers) {
  std::vector<std::array<int, 3>> found;
  for (int pz = ranks; pz >= 1; --pz) {
    if (ranks % pz) continue;
    for (int py = ranks / pz; py >= 1; --py) {
      if ((ranks / pz) % py) continue;
      const std::array<int, 3> p = {ranks / pz / py, py, pz};
      bool fits = true;
      for (int a = 0; a < 3; ++a)
        fits = fits && (p[a] == 1 || cells[a] / p[a] >= min_block_nodes(layers));
      if (fits) found.push_back(p);
    }
  }
  return found;
}

std::array<int, 3> choose_blocks(int ranks, const std::array<int, 3>& cells,
                                 const std::array<bool, 3>& periodic, const std::string& key,
                                 int layers) {
  std::array<int, 3> best = {0, 0, 0};
  double best_surface = std::numeric_limits<double>::infinity();
  for (const std::array<int, 3>& p :
       block_candidates(ranks, cells, layers)) {  // ties: the first wins
    const double s = halo_surface(p, cells, periodic);
    if (s < best_surface) {
      best_surface = s;
      best = p;
    }
  }
  if (best[0] == 0)
    throw InputError(key, std::to_string(ranks),
                     "a rank count whose blocks of the " + triple(cells) +
                         " lattice are each at least " + std::to_string(min_block_nodes(layers)) +
                         " nodes wide on every split axis");
  return best;
}

BlockLayout make_block_layout(const std::array<int, 3>& cells, const std::array<bool, 3>& periodic,
                              const std::array<int, 3>& blocks, int rank, int layers) {
  BlockLayout l;
  l.layers = layers;
  l.cells = cells;
  l.blocks = blocks;
  l.rank = rank;
  l.coords = {rank % blocks[0], (rank / blocks[0]) % blocks[1], rank / (blocks[0] * blocks[1])};
  for (int a = 0; a < 3; ++a) {
    const int b = l.coords[a], p = blocks[a];
    l.first[a] = block_start(b, cells[a], p);
    l.count[a] = block_start(b + 1, cells[a], p) - l.first[a];
    if (p == 1) continue;  // unsplit: the whole axis, periodic or walled as the lattice
    auto rank_at = [&](int bb) {
      std::array<int, 3> c = l.coords;
      c[a] = bb;
      return c[0] + blocks[0] * (c[1] + blocks[1] * c[2]);
    };
    if (b > 0 || periodic[a]) {
      l.halo_lo[a] = layers;
      l.rank_lo[a] = rank_at((b + p - 1) % p);
    }
    if (b < p - 1 || periodic[a]) {
      l.halo_hi[a] = layers;
      l.rank_hi[a] = rank_at((b + 1) % p);
    }
  }
  return l;
}

}  // namespace rwmi
