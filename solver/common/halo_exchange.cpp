#include "solver/common/halo_exchange.hpp"

#include <algorithm>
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

int HaloExchange::sent_layer(int axis, int side, int layers) const {
  const int lo_halo = layout_.halo_lo[axis];
  return side == 0 ? lo_halo : lo_halo + layout_.count[axis] - layers;
}

int HaloExchange::filled_layer(int axis, int side, int layers) const {
  const int lo_halo = layout_.halo_lo[axis];
  return side == 0 ? lo_halo + layout_.count[axis] : lo_halo - layers;
}

void HaloExchange::exchange(const SoaField& field, int layers) {
  if (layers <= 0) layers = layout_.layers;
  bytes_sent_ = 0;
  for (int a = 0; a < 3; ++a) {
    if (!layout_.split(a)) continue;
    const std::size_t bytes = slab_bytes(field, a, layers);
    send_.resize(bytes);
    recv_.resize(bytes);
    // The first interior layers go down, the hi halo is filled from above; then the reverse.
    for (int side = 0; side < 2; ++side) {
      const int dest = layout_.send_to(a, side), source = layout_.receive_from(a, side);
      if (dest >= 0) copy_slab(field, a, sent_layer(a, side, layers), layers, send_.data(), true);
      comm_.sendrecv(send_.data(), dest >= 0 ? bytes : 0, dest, recv_.data(),
                     source >= 0 ? bytes : 0, source, 2 * a + side);
      if (source >= 0)
        copy_slab(field, a, filled_layer(a, side, layers), layers, recv_.data(), false);
      if (dest >= 0) bytes_sent_ += bytes;
    }
  }
}

void HaloExchange::accumulate(double* field) {
  const SoaField f{field, 0, 1, static_cast<int>(sizeof(double))};
  for (int a = 2; a >= 0; --a) {
    if (!layout_.split(a)) continue;
    const std::size_t bytes = slab_bytes(f, a, 1);
    send_.resize(bytes);
    recv_.resize(bytes);
    for (int side = 0; side < 2; ++side) {
      // The reverse of an exchange pass: side 0 sends the lower halo's inner layer down, onto
      // the neighbour's last interior layer; side 1 the upper one up, onto its first.
      const int dest = layout_.send_to(a, side), source = layout_.receive_from(a, side);
      const int halo = filled_layer(a, 1 - side, 1);
      if (dest >= 0) copy_slab(f, a, halo, 1, send_.data(), true);
      comm_.sendrecv(send_.data(), dest >= 0 ? bytes : 0, dest, recv_.data(),
                     source >= 0 ? bytes : 0, source, 10 + 2 * a + side);
      if (dest >= 0) {  // zero the halo that was sent
        std::fill(send_.begin(), send_.end(), std::uint8_t{0});
        copy_slab(f, a, halo, 1, send_.data(), false);
      }
      if (source >= 0) add_slab(field, a, sent_layer(a, 1 - side, 1), recv_.data());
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
  if (layers <= 0) layers = layout_.layers;
  bytes_sent_ = 0;
  int a = 0;
  while (!layout_.split(a)) ++a;
  posted_axis_ = a;
  posted_layers_ = layers;
  const std::size_t bytes = slab_bytes(field, a, layers);
  for (int side = 0; side < 2; ++side) {
    const int dest = layout_.send_to(a, side), source = layout_.receive_from(a, side);
    posted_send_[side].resize(bytes);
    posted_recv_[side].resize(bytes);
    if (dest >= 0)
      copy_slab(field, a, sent_layer(a, side, layers), layers, posted_send_[side].data(), true);
    comm_.post_sendrecv(posted_send_[side].data(), dest >= 0 ? bytes : 0, dest,
                        posted_recv_[side].data(), source >= 0 ? bytes : 0, source, 2 * a + side);
    if (dest >= 0) bytes_sent_ += bytes;
  }
}

void HaloExchange::finish(const SoaField& field) {
  comm_.wait_posted();
  const int a = posted_axis_, layers = posted_layers_;
  for (int side = 0; side < 2; ++side)
    if (layout_.receive_from(a, side) >= 0)
      copy_slab(field, a, filled_layer(a, side, layers), layers, posted_recv_[side].data(), false);
}

}  // namespace rwmi
