// Replays the kept fuzz corpus (tests/fuzz/corpus/scene, tests/fuzz/corpus/mesh) and every
// crash reproducer through the fuzz targets' entry points: each input is either accepted or
// refused with an rwmi::InputError; a crash, an internal error or (in a sanitizer build) a
// report fails the test.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_entries.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> inputs(const std::string& folder) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(RWMI_FUZZ_CORPUS_DIR) / folder;
  if (fs::is_directory(dir))
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file()) files.push_back(entry.path());
  return files;
}

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <class Entry>
void replay(const std::string& folder, Entry entry, std::size_t at_least) {
  const std::vector<fs::path> files = inputs(folder);
  EXPECT_GE(files.size(), at_least) << "corpus " << folder << " is missing";
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const std::string bytes = bytes_of(file);
    EXPECT_NO_THROW(entry(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
  }
}

}  // namespace

TEST(FuzzCorpus, SceneInputsAreAcceptedOrRefusedClearly) {
  replay("scene", rwmi::fuzz::scene_input, 10);
}

TEST(FuzzCorpus, MeshInputsAreAcceptedOrRefusedClearly) {
  replay("mesh", rwmi::fuzz::mesh_input, 10);
}

TEST(FuzzCorpus, CrashReproducersAreRefusedClearly) {
  replay("crashes/scene", rwmi::fuzz::scene_input, 0);
  replay("crashes/mesh", rwmi::fuzz::mesh_input, 0);
}
