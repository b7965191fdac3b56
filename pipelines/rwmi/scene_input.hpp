#pragma once
// How the commands get their scene: a scene file, or the embedded default scene when no file
// is given, with the --set overrides applied before validation.
#include <filesystem>
#include <string>
#include <vector>

#include "solver/scene/scene.hpp"

namespace rwmi {

// Loads and validates; throws rwmi::InputError on any problem.
scene::Scene load_command_scene(const std::string& scene_path,
                                const std::vector<std::string>& overrides);

// "the embedded default scene" or the path, for messages.
std::string scene_origin(const std::string& scene_path);

// Creates the output folder and probes that files can be written there; throws InputError
// naming output.dir (exit 2) otherwise, before a run starts rather than after its first steps.
void prepare_output_dir(const std::filesystem::path& dir);

}  // namespace rwmi
