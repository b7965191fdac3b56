#pragma once
// Reading and validating scene files (docs/scene.md is the reference of every key). Every
// problem is reported as ONE rwmi::InputError naming the JSON path, the offending value and
// what is valid; nothing is written before a scene has passed validation.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/scene/scene.hpp"

namespace rwmi::scene {

// Parses JSON text (comments allowed); a syntax error becomes InputError(origin, ...).
nlohmann::json parse_json_text(const std::string& text, const std::string& origin);

// Applies one "key.path=value" override: value is parsed as JSON, falling back to a plain
// string (so --set output.dir=run1 works). Intermediate objects are created as needed; an
// array element is addressed by its index (solute.sources.0.count). Whether the final key is
// valid is decided by validation, which names it.
void apply_override(nlohmann::json& scene, const std::string& assignment);

// Validates `scene` and returns the typed Scene. `base_dir` resolves relative paths inside the
// scene (solute sources from files); output.dir stays relative to the working directory.
Scene build_scene(const nlohmann::json& scene, const std::filesystem::path& base_dir);

// Reads `path`, applies the overrides in order and validates.
Scene load_scene_file(const std::filesystem::path& path,
                      const std::vector<std::string>& overrides = {});
// Same for scene text (the embedded default scene); `origin` names it in messages.
Scene load_scene_text(const std::string& text, const std::string& origin,
                      const std::vector<std::string>& overrides = {},
                      const std::filesystem::path& base_dir = ".");

}  // namespace rwmi::scene
