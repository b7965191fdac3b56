#pragma once
// The `particles` section of a scene (metaball particles moved by the DEM, paper §2.2) and the
// numerics.dem_* keys. docs/scene.md lists every key with its unit, default and range.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "solver/scene/scene.hpp"

namespace rwmi::scene {

// Shapes (files scaled to their equivalent radius, sphero-metaball cores fitted), materials,
// forces, walls and bodies (explicit ones, then the random fills). Throws InputError.
BodiesConfig read_particles(const nlohmann::json& value, const DomainConfig& domain,
                            double fluid_density, const std::filesystem::path& base_dir);

// numerics.dem_dt and numerics.dem_safety: the DEM sub-step (default: the largest step
// numerics.dt / n within dem_safety x the critical step) and the sub-step count, checked
// against the critical time step of the bodies. Rejects the keys without particles.
void finish_dem(const nlohmann::json& numerics, Scene& scene);

}  // namespace rwmi::scene
