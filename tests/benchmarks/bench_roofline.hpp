#pragma once
// The LBM's roofline: an in-place read-and-write of 19 separate arrays (bench_memory.cpp),
// each cell reading one value from each of 19 arrays and writing 19 back -- the access
// pattern of the AA kernel with a trivial collision -- in the LBM's own padded layout.
#include <functional>

#include "solver/common/parallel.hpp"

namespace rwmi::bench {

// Cells per second of the probe over `cells` cells of `value_bytes` (4: float, 8: double)
// values on `threads` threads; measured once per argument set (about 0.5 s) and cached.
double roofline_cells_per_second(int value_bytes, int threads, index_t cells);

// A probe of its own (arrays allocated and first touched now, freed with the function): each
// call is one pass over all cells on the current thread count. For measurements interleaved
// with the LBM's, so that both see the same machine load.
std::function<void()> make_roofline_pass(int value_bytes, index_t cells);

}  // namespace rwmi::bench
