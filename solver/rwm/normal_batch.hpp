#pragma once
// Vectorised counter-based normals for a batch of kNormalBatch particles: the same Philox4x32-10
// words as rwmi::philox_words and the same Box-Muller transform as rwmi::counter_normals3
// (solver/common/rng.hpp, the readable reference), written as straight loops over small arrays
// so that gcc -O3 -march=native turns them into SIMD code. log, sin and cos are polynomial
// approximations accurate to about 1e-15 relative (see normal_batch.cpp), so the normals agree
// with the reference to ~1e-13 absolute.
#include <cstdint>

namespace rwmi {

constexpr int kNormalBatch = 16;

// words[r][i] = philox_words(seed, ids[i], counter)[r] for i < kNormalBatch.
void philox_words_batch(std::uint64_t seed, const std::uint64_t* ids, std::uint64_t counter,
                        std::uint32_t words[4][kNormalBatch]);

// (n0[i], n1[i], n2[i]) ~= counter_normals3(seed, ids[i], counter).
void counter_normals3_batch(std::uint64_t seed, const std::uint64_t* ids, std::uint64_t counter,
                            double* n0, double* n1, double* n2);

// The approximations, exposed for tests: log(u) for u in (0, 1]; sin and cos of 2 pi v for
// v in [0, 1).
double fast_log_unit(double u);
void fast_sincos_turns(double v, double& s, double& c);

}  // namespace rwmi
