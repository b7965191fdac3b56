#pragma once
// The paper's §4 scenes, built into the binary for `rwmi study oscillator`: the text of
// pipelines/scenes/paper_4_oscillator.json (full) or paper_4_oscillator_quick.json (quick).
namespace rwmi {

const char* oscillator_scene_text(bool quick);
// The folder of the scene files in the source tree: their relative shape-file paths resolve
// from there.
const char* oscillator_scene_dir();

}  // namespace rwmi
