#pragma once
// Initial placement of bodies for scenes: random sequential addition of bounding spheres
// (each new centre drawn uniformly in the region, rejected while its sphere overlaps one placed
// before), uniformly random orientations and Gaussian velocities. Every draw comes from the
// counter RNG (solver/common/rng.hpp) keyed by (seed, body index, what is drawn), so a fill is
// the same with every compiler and standard library, and one body's draws do not depend on
// how many attempts the others needed.
#include <cstdint>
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

// A rotation drawn uniformly from SO(3) for body `body` of a fill with `seed` (Shoemake's
// subgroup algorithm: a uniform point on the unit 3-sphere from three uniform numbers).
Eigen::Quaterniond random_orientation(std::uint64_t seed, std::uint64_t body);

// A velocity with independent normal components of mean 0 and standard deviation `speed`.
Vec3 random_velocity(std::uint64_t seed, std::uint64_t body, double speed);

}  // namespace rwmi::dem
