#pragma once
// The parallel VTK XML files of a distributed run (DESIGN.md, "Output"): a .pvti lists each
// rank's .vti piece with its extent in the whole grid, a .pvtp each rank's .vtp piece; ParaView
// and VTK's vtkXMLP*Reader assemble them. Each rank writes its own piece with vtk_writers.hpp;
// rank 0 writes the summary file (temporary name + rename, like every output).
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "solver/io/vtk_writers.hpp"

namespace rwmi::io {

// One point array as the pieces store it: its name, components and VTK type ("Float32",
// "Int32", "UInt64").
struct ArrayDescriptor {
  std::string name;
  int components = 1;
  std::string type = "Float32";
};

struct ImagePiece {
  std::array<index_t, 3> first = {0, 0, 0}, cells = {1, 1, 1};
  std::string file;  // relative to the .pvti
};

// The arrays write_vti stores for `fields` (all Float32 but integer fields, Int32).
std::vector<ArrayDescriptor> describe_node_fields(const std::vector<NodeField>& fields);

// `whole` is the whole grid (lo, dx, cells); the first 3-component array is the active vectors,
// the first scalar the active scalars, as in write_vti.
void write_pvti(const std::filesystem::path& path, const GridGeometry& whole,
                const std::vector<ImagePiece>& pieces, const std::vector<ArrayDescriptor>& arrays);
// The pieces written by write_particle_cloud_vtp (Float32 points, UInt64 particle_id).
void write_particle_pvtp(const std::filesystem::path& path, const std::vector<std::string>& pieces);

}  // namespace rwmi::io
