#pragma once
// The embedded default scene: the text of pipelines/scenes/default.json, built into the binary
// (CMake reads the file at configure time, so the JSON file is the single source).
namespace rwmi {

const char* default_scene_text();
// The folder of pipelines/scenes/default.json in the source tree: its relative paths (the
// particle shape file) are looked up there, then in the working directory.
const char* default_scene_dir();

}  // namespace rwmi
