#pragma once
// The `fluid` section of a scene (a prescribed flow, or the lattice Boltzmann fluid with its
// face boundaries) and the numerics keys of the lattice Boltzmann solver. docs/scene.md lists
// every key with its unit, default and range.
#include <nlohmann/json.hpp>

#include "solver/scene/scene.hpp"

namespace rwmi::scene {

// Throws InputError naming the key, the value and the valid range.
FluidConfig read_fluid(const nlohmann::json& value, const DomainConfig& domain);

// numerics.collision, trt_magic, smagorinsky, precision, streaming, mach_limit and the time
// step of an lbm scene, validated against the lattice (Units, stability). Rejects the keys
// for a prescribed flow.
void finish_lbm(const nlohmann::json& numerics, Scene& scene);

}  // namespace rwmi::scene
