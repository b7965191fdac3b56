#pragma once
// The DEM's loop policy, in one place. Loops over bodies, over candidate pairs and over the
// broad phase's blocks of bodies go through rwmi::for_each_index (solver/common/parallel.hpp,
// OpenMP, static schedule) for large sets, and are plain loops below the thresholds here, where
// a parallel region costs more than the work. Every item is processed
// independently (results per item, summed serially afterwards), so the result is the same
// either way and for any thread count.
#include "solver/common/parallel.hpp"

namespace rwmi::dem {

// Bodies or pairs: serial below this many items.
inline constexpr index_t kSerialBelow = 256;
// The broad phase scans bodies in blocks of this many (each block writes its own pair list);
// the blocks run in parallel when there are two or more.
inline constexpr index_t kBodyBlock = 256;

namespace detail {
template <class Item>
void serial_below_threshold(index_t n, Item&& item) {
  if (n < kSerialBelow) {
    for (index_t i = 0; i < n; ++i) item(i);
  } else {
    for_each_index(n, item);
  }
}
}  // namespace detail

// body(i) for every body i in [0, bodies).
template <class Body>
void for_each_body(index_t bodies, Body&& body) {
  detail::serial_below_threshold(bodies, body);
}

// pair(p) for every candidate pair p in [0, pairs).
template <class Pair>
void for_each_pair(index_t pairs, Pair&& pair) {
  detail::serial_below_threshold(pairs, pair);
}

// block(b) for every block b in [0, blocks) of kBodyBlock bodies.
template <class Block>
void for_each_body_block(index_t blocks, Block&& block) {
  if (blocks == 1) {
    block(0);
  } else {
    for_each_index(blocks, block);
  }
}

}  // namespace rwmi::dem
