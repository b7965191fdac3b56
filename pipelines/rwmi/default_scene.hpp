#pragma once
// The embedded default scene: the text of pipelines/scenes/default.json, built into the binary
// (CMake reads the file at configure time, so the JSON file is the single source).
namespace rwmi {

const char* default_scene_text();

}  // namespace rwmi
