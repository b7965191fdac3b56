// libFuzzer target: scene files (tests/fuzz/README.md).
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_entries.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rwmi::fuzz::scene_input(data, size);
  return 0;
}
