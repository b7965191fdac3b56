#pragma once
// The `solute` section of a scene: diffusion, mass, seed, binning, concentration volume and the
// sources (point, box, band, sphere, position file), each checked against the domain. docs/scene.md
// lists every key.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "solver/scene/scene.hpp"

namespace rwmi::scene {

// `base_dir` resolves position files. Throws InputError naming the key, value and range.
SoluteConfig read_solute(const nlohmann::json& value, const DomainConfig& domain,
                         const std::filesystem::path& base_dir);

}  // namespace rwmi::scene
