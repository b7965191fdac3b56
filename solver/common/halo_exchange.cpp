#include "solver/common/halo_exchange.hpp"

#include <cstring>

namespace rwmi {

std::size_t HaloExchange::slab_bytes(const SoaField& f, int axis, int layers) const {
  const std::array<int, 3> e = layout_.extended();
  std::size_t nodes = static_cast<std::size_t>(layers);
  for (int a = 0; a < 3; ++a)
    if (a != axis) nodes *= static_cast<std::size_t>(e[a]);
  return nodes * static_cast<std::size_t>(f.components) * static_cast<std::size_t>(f.value_bytes);
}

void HaloExchange::copy_slab(const SoaField& f, int axis, int lo, int layers, std::uint8_t* buffer,
                             bool pack) const {
  const std::array<int, 3> e = layout_.extended();
  std::array<int, 3> from = {0, 0, 0}, to = e;
  from[axis] = lo;
  to[axis] = lo + layers;
  const std::size_t vb = static_cast<std::size_t>(f.value_bytes);
  const std::size_t run = static_cast<std::size_t>(to[0] - from[0]) * vb;
  auto* base = static_cast<std::uint8_t*>(f.data);
  std::size_t offset = 0;
  for (int c = 0; c < f.components; ++c) {
    std::uint8_t* component = base + static_cast<std::size_t>(c) * f.stride * vb;
    for (int k = from[2]; k < to[2]; ++k)
      for (int j = from[1]; j < to[1]; ++j) {
        const std::size_t n = static_cast<std::size_t>(from[0]) +
                              static_cast<std::size_t>(e[0]) * (static_cast<std::size_t>(j) +
                                                                static_cast<std::size_t>(e[1]) * k);
        std::uint8_t* values = component + n * vb;
        if (pack)
          std::memcpy(buffer + offset, values, run);
        else
          std::memcpy(values, buffer + offset, run);
        offset += run;
      }
  }
}

void HaloExchange::exchange(const SoaField& field, int layers) {
  bytes_sent_ = 0;
  for (int a = 0; a < 3; ++a) {
    if (!layout_.split(a)) continue;
    const std::size_t bytes = slab_bytes(field, a, layers);
    send_.resize(bytes);
    recv_.resize(bytes);
    const int lo_halo = layout_.halo_lo[a], end = lo_halo + layout_.count[a];
    // The first interior layers go down, the hi halo is filled from above; then the reverse.
    for (int side = 0; side < 2; ++side) {
      const int dest = side == 0 ? layout_.rank_lo[a] : layout_.rank_hi[a];
      const int source = side == 0 ? layout_.rank_hi[a] : layout_.rank_lo[a];
      const int send_from = side == 0 ? lo_halo : end - layers;
      const int recv_into = side == 0 ? end : lo_halo - layers;
      if (dest >= 0) copy_slab(field, a, send_from, layers, send_.data(), true);
      comm_.sendrecv(send_.data(), dest >= 0 ? bytes : 0, dest, recv_.data(),
                     source >= 0 ? bytes : 0, source, 2 * a + side);
      if (source >= 0) copy_slab(field, a, recv_into, layers, recv_.data(), false);
      if (dest >= 0) bytes_sent_ += bytes;
    }
  }
}

void HaloExchange::accumulate(double* field) {
  const SoaField f{field, 0, 1, static_cast<int>(sizeof(double))};
  for (int a = 2; a >= 0; --a) {
    if (!layout_.split(a)) continue;
    const std::size_t bytes = slab_bytes(f, a, 1);
    const int lo_halo = layout_.halo_lo[a], end = lo_halo + layout_.count[a];
    for (int side = 0; side < 2; ++side) {
      // Side 0: the lower halo's inner layer goes down, onto the neighbour's last interior
      // layer; side 1: the upper one goes up, onto its first.
      const int dest = side == 0 ? layout_.rank_lo[a] : layout_.rank_hi[a];
      const int source = side == 0 ? layout_.rank_hi[a] : layout_.rank_lo[a];
      const int halo = side == 0 ? lo_halo - 1 : end;
      const int onto = side == 0 ? end - 1 : lo_halo;
      send_.assign(bytes, 0);
      recv_.assign(bytes, 0);
      if (dest >= 0) copy_slab(f, a, halo, 1, send_.data(), true);
      comm_.sendrecv(send_.data(), dest >= 0 ? bytes : 0, dest, recv_.data(),
                     source >= 0 ? bytes : 0, source, 10 + 2 * a + side);
      if (dest >= 0) {  // zero the halo that was sent
        std::vector<std::uint8_t> zeros(bytes, 0);
        copy_slab(f, a, halo, 1, zeros.data(), false);
      }
      if (source >= 0) add_slab(field, a, onto, recv_.data());
    }
  }
}

// The slab of one layer at `layer` along `axis`, plus the values in `buffer` (as packed).
void HaloExchange::add_slab(double* field, int axis, int layer, const std::uint8_t* buffer) const {
  const std::array<int, 3> e = layout_.extended();
  std::array<int, 3> from = {0, 0, 0}, to = e;
  from[axis] = layer;
  to[axis] = layer + 1;
  std::size_t offset = 0;
  for (int k = from[2]; k < to[2]; ++k)
    for (int j = from[1]; j < to[1]; ++j)
      for (int i = from[0]; i < to[0]; ++i) {
        double v;
        std::memcpy(&v, buffer + offset, sizeof v);
        field[static_cast<std::size_t>(i) +
              static_cast<std::size_t>(e[0]) *
                  (static_cast<std::size_t>(j) + static_cast<std::size_t>(e[1]) * k)] += v;
        offset += sizeof v;
      }
}

bool HaloExchange::overlappable() const {
  return layout_.split(0) + layout_.split(1) + layout_.split(2) == 1;
}

void HaloExchange::start(const SoaField& field, int layers) {
  bytes_sent_ = 0;
  int a = 0;
  while (!layout_.split(a)) ++a;
  posted_axis_ = a;
  posted_layers_ = layers;
  const std::size_t bytes = slab_bytes(field, a, layers);
  const int lo_halo = layout_.halo_lo[a], end = lo_halo + layout_.count[a];
  for (int side = 0; side < 2; ++side) {
    const int dest = side == 0 ? layout_.rank_lo[a] : layout_.rank_hi[a];
    const int source = side == 0 ? layout_.rank_hi[a] : layout_.rank_lo[a];
    posted_send_[side].resize(bytes);
    posted_recv_[side].resize(bytes);
    if (dest >= 0)
      copy_slab(field, a, side == 0 ? lo_halo : end - layers, layers, posted_send_[side].data(),
                true);
    comm_.post_sendrecv(posted_send_[side].data(), dest >= 0 ? bytes : 0, dest,
                        posted_recv_[side].data(), source >= 0 ? bytes : 0, source, 2 * a + side);
    if (dest >= 0) bytes_sent_ += bytes;
  }
}

void HaloExchange::finish(const SoaField& field) {
  comm_.wait_posted();
  const int a = posted_axis_, layers = posted_layers_;
  const int lo_halo = layout_.halo_lo[a], end = lo_halo + layout_.count[a];
  for (int side = 0; side < 2; ++side) {
    const int source = side == 0 ? layout_.rank_hi[a] : layout_.rank_lo[a];
    if (source >= 0)
      copy_slab(field, a, side == 0 ? end : lo_halo - layers, layers, posted_recv_[side].data(),
                false);
  }
}

}  // namespace rwmi
