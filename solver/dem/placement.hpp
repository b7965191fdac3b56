#pragma once
// Initial placement of particles for scenes: random sequential addition of bounding spheres
// (each new centre drawn uniformly in the region, rejected while its sphere overlaps one placed
// before), and uniformly random orientations. Deterministic for a given seed.
#include <cstdint>
#include <random>
#include <vector>

#include "solver/common/pose.hpp"
#include "solver/common/vec.hpp"

namespace rwmi::dem {

struct Sphere {
  Vec3 centre = Vec3::Zero();
  double radius = 0.0;
};

// Centres for spheres of the given radii, in the given order, each sphere inside [lo, hi] and
// disjoint from the others and from `occupied` (placed largest first). Returns fewer centres
// (a failure; the caller reports it) when a sphere finds no free spot in `attempts` draws.
std::vector<Vec3> random_sequential_fill(const Vec3& lo, const Vec3& hi,
                                         const std::vector<double>& radii, std::uint64_t seed,
                                         const std::vector<Sphere>& occupied = {},
                                         int attempts = 2000);

// A rotation drawn uniformly from SO(3) (normalised 4D Gaussian).
Eigen::Quaterniond random_orientation(std::mt19937_64& rng);

}  // namespace rwmi::dem
