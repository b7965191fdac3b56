#include "tests/fuzz/fuzz_entries.hpp"

#include <string>

#include "solver/common/error.hpp"
#include "solver/imaging/mesh_io.hpp"

namespace rwmi::fuzz {

void mesh_input(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  static const char* const kFormats[4] = {"stl", "ply", "obj", "vtp"};
  const std::string format = kFormats[data[0] % 4];
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    (void)surface_mesh_from_bytes(bytes, format, "fuzz." + format);
  } catch (const InputError&) {
  }
}

}  // namespace rwmi::fuzz
