#pragma once
// How the commands get their scene: a scene file, or the embedded default scene when no file
// is given, with the --set overrides applied before validation.
#include <string>
#include <vector>

#include "solver/scene/scene.hpp"

namespace rwmi {

// Loads and validates; throws rwmi::InputError on any problem.
scene::Scene load_command_scene(const std::string& scene_path,
                                const std::vector<std::string>& overrides);

// "the embedded default scene" or the path, for messages.
std::string scene_origin(const std::string& scene_path);

}  // namespace rwmi
