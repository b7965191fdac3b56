#pragma once
// Initial solute: point source, uniform box or band, uniform sphere, or points from a file.
// Each function appends `count` particles with ids first_id, first_id + 1, ... and returns the
// number appended (the caller records it with SoluteLedger::record_injected). Random positions
// come from Philox keyed by (seed, particle id, counter with bit 63 set), so they are
// deterministic given the seed and never collide with the walk's (seed, id, step) draws.
#include <cstdint>
#include <string>

#include "solver/common/vec.hpp"
#include "solver/rwm/solute_particles.hpp"

namespace rwmi {

std::uint64_t add_point_source(SoluteParticles& particles, const Vec3& position,
                               std::uint64_t count, std::uint64_t first_id);

// Uniform in the box [lo, hi) (a band is a box spanning the domain in two axes).
std::uint64_t add_uniform_box(SoluteParticles& particles, const Vec3& lo, const Vec3& hi,
                              std::uint64_t count, std::uint64_t first_id, std::uint64_t seed);

// Uniform in the ball |x - centre| < radius.
std::uint64_t add_uniform_sphere(SoluteParticles& particles, const Vec3& centre, double radius,
                                 std::uint64_t count, std::uint64_t first_id, std::uint64_t seed);

// Points "x y z" (metres) one per line, separated by spaces, tabs or commas; blank lines and
// lines starting with '#' are skipped, a first line that is not numeric is taken as a header.
// Throws rwmi::InputError(key, ...) when the file cannot be read or a line is malformed.
std::uint64_t add_points_from_file(SoluteParticles& particles, const std::string& path,
                                   std::uint64_t first_id, const std::string& key = "solute.file");

}  // namespace rwmi
