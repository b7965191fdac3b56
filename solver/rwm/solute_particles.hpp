#pragma once
// Solute particles as structure of arrays (paper §2.1): positions in double (metres) and a
// stable 64-bit id. The id keys the counter-based generator (seed, id, step), so a particle's
// random displacements do not depend on where it sits in the arrays (sorting, compaction) nor on
// the thread count.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "solver/common/vec.hpp"

namespace rwmi {

class SoluteParticles {
 public:
  std::vector<double> x, y, z;
  std::vector<std::uint64_t> id;

  // Positions before the last random_walk_step (after sorting, before the move), kept only when
  // track_previous(true): the hook for solute-particle coupling (paper Fig. 2, cases I-IV need
  // the old and the new position of every particle). Empty otherwise.
  std::vector<double> x_prev, y_prev, z_prev;

  std::size_t size() const { return x.size(); }
  bool empty() const { return x.empty(); }
  void reserve(std::size_t n);
  void clear();
  void push_back(const Vec3& position, std::uint64_t particle_id);
  Vec3 position(std::size_t i) const { return Vec3(x[i], y[i], z[i]); }

  void track_previous(bool on);
  bool tracks_previous() const { return track_previous_; }

  // Marks particle i for removal (its x becomes a NaN with rwmi's own payload, kRemovalMark);
  // remove_marked() then drops every marked particle, keeping the order of the others (stable,
  // so results stay deterministic), and returns how many it removed. Works on the *_prev
  // arrays too when they are kept. A NaN from arithmetic (a blow-up) has another bit pattern:
  // it is never taken for a mark, so it is reported, not silently deleted.
  void mark_for_removal(std::size_t i);
  static constexpr std::uint64_t kRemovalMark = 0x7ff8'0000'4d41'524bULL;  // quiet NaN "MARK"
  static bool is_marked(double x_value) {
    std::uint64_t bits;
    std::memcpy(&bits, &x_value, sizeof bits);
    return bits == kRemovalMark;
  }
  std::size_t remove_marked();

  // Removes particles whose keep[i] is false (same stable order); returns how many it removed.
  std::size_t remove_if_not(const std::vector<bool>& keep);

  // Reorders all arrays by the permutation `order` (new index k holds old particle order[k]).
  void permute(const std::vector<std::uint32_t>& order);

  // Reusable buffers for sorting and permuting (they only grow, so steady-state steps allocate
  // nothing); not part of the particle state.
  struct Scratch {
    std::vector<double> real;
    std::vector<std::uint64_t> ids;
    std::vector<std::uint32_t> keys, order, counts;
  };
  Scratch scratch;

 private:
  bool track_previous_ = false;
};

}  // namespace rwmi
