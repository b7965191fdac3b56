#pragma once
// Halo exchange of a structure-of-arrays field on a rank's extended block (block_decomposition
// .hpp): `components` arrays of `stride` values each, node n = i + X (j + Y k) of the extended
// X x Y x Z block. For each split axis in the order x, y, z, the `layers` interior layers next
// to each side go to the neighbour across it and its layers fill the halo; a slab spans the
// whole extended block in the other axes, so the edges and corners are filled by the later
// axes (the D3Q19 diagonals need them).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "solver/common/block_decomposition.hpp"
#include "solver/common/communicator.hpp"

namespace rwmi {

struct SoaField {
  void* data = nullptr;
  std::int64_t stride = 0;  // values between two components' arrays
  int components = 1;
  int value_bytes = 8;
};

class HaloExchange {
 public:
  HaloExchange(Communicator& comm, const BlockLayout& layout) : comm_(comm), layout_(layout) {}
  // Fills the halo layers (up to `layers` <= BlockLayout::layers deep; 0: all of them) of
  // `field` from the neighbours.
  void exchange(const SoaField& field, int layers = 0);
  // The same in two halves, so that work that does not read the halo runs in between: start
  // packs what this rank sends (its interior layers as they are now) and posts the messages;
  // finish waits for them and fills the halo. Only for a block split along exactly one axis
  // (overlappable()): with several, a later axis's slabs carry the earlier one's halo.
  bool overlappable() const;
  void start(const SoaField& field, int layers = 0);
  void finish(const SoaField& field);
  void progress() { comm_.progress_posted(); }
  // The reverse: what was deposited in the inner halo layer (a cloud-in-cell binning reaches
  // one node beyond the block) is added to the neighbour's node there, and the halo zeroed.
  // The axes go in reverse order (z, y, x) over the whole extended block, so a deposit in a
  // corner reaches its owner through the later axes; each halo is zeroed once sent, so nothing
  // is counted twice. `field` is one double per node of the extended block.
  void accumulate(double* field);
  // Bytes sent by this rank in the last exchange (the bandwidth model).
  std::size_t bytes_sent() const { return bytes_sent_; }

 private:
  // The slab of nodes [lo, lo + layers) along `axis`, the whole extended block across it,
  // copied out of (pack) or into (unpack) `buffer`.
  void copy_slab(const SoaField& f, int axis, int lo, int layers, std::uint8_t* buffer,
                 bool pack) const;
  std::size_t slab_bytes(const SoaField& f, int axis, int layers) const;
  // The first of the `layers` layers a pass (BlockLayout::send_to) sends: the interior's first
  // ones (side 0) or last ones (side 1); and the first halo layer it fills, above (side 0) or
  // below (side 1) the interior.
  int sent_layer(int axis, int side, int layers) const;
  int filled_layer(int axis, int side, int layers) const;
  void add_slab(double* field, int axis, int layer, const std::uint8_t* buffer) const;

  Communicator& comm_;
  BlockLayout layout_;
  std::vector<std::uint8_t> send_, recv_;
  std::vector<std::uint8_t> posted_send_[2], posted_recv_[2];  // per side: lo, hi
  int posted_axis_ = -1, posted_layers_ = 0;
  std::size_t bytes_sent_ = 0;
};

}  // namespace rwmi
