#pragma once
// The inputs rwmi's fuzz targets feed to its parsers, shared by the libFuzzer executables
// (fuzz_scene.cpp, fuzz_mesh.cpp, built with -DRWMI_FUZZ=ON) and by the corpus replay test
// (test_fuzz_corpus.cpp, every build). Each returns normally for accepted input and for an
// rwmi::InputError; anything else (another exception, a crash, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdint>

namespace rwmi::fuzz {

// The bytes as a scene file (resolved against the source tree, so the data/particles shapes
// load), then validated as `rwmi check` does.
void scene_input(const std::uint8_t* data, std::size_t size);
// The first byte picks the format (stl, ply, obj, vtp), the rest is the mesh file.
void mesh_input(const std::uint8_t* data, std::size_t size);

}  // namespace rwmi::fuzz
