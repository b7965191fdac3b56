#pragma once
// VTK XML writers for rwmi's outputs (DESIGN.md, "Output"):
//   .vti  node fields on the cell-centred lattice (origin lo + dx/2, spacing dx), float32;
//   .vtp  solute particle clouds, one vertex cell per point, a `particle_id` array;
// both appended raw (no base64), UInt64 headers, LZ4-compressed, with field data `TimeValue`
// [s] and the SI unit of every array recorded as a field-data string array `<name>_unit`.
// Every file is written to a temporary name and renamed (atomic_file.hpp).
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "solver/common/vec.hpp"

namespace rwmi::io {

using index_t = std::int64_t;

// The lattice: cells[a] = round((hi_a - lo_a) / dx) nodes per axis, node (i,j,k) at the cell
// centre lo + (i+0.5, j+0.5, k+0.5) dx, linear index n = i + N_x (j + N_y k).
struct GridGeometry {
  Vec3 lo = Vec3::Zero();
  double dx = 1.0;
  std::array<index_t, 3> cells = {1, 1, 1};
  // A piece of a larger grid (one rank's block, listed by a .pvti): the global index of its node
  // 0; `lo` stays the whole grid's minimum, so the piece's extent is first .. first + cells - 1.
  std::array<index_t, 3> first = {0, 0, 0};
  index_t node_count() const { return cells[0] * cells[1] * cells[2]; }
};

// One node field: 1 component (scalar) or 3 (vector), each a structure-of-arrays column of
// node_count() values, given as double or as float (written as Float32), or as one int32
// column (written as Int32, e.g. the solid map); the other column lists are empty.
struct NodeField {
  std::string name;
  std::string unit;
  std::vector<const double*> columns;
  std::vector<const float*> float_columns;
  std::vector<const std::int32_t*> int_columns;

  int component_count() const;
  float value(int component, index_t node) const;
  bool is_integer() const { return !int_columns.empty(); }

  static NodeField scalar(std::string name, std::string unit, const std::vector<double>& values);
  static NodeField scalar(std::string name, std::string unit, const std::vector<float>& values);
  static NodeField scalar(std::string name, std::string unit,
                          const std::vector<std::int32_t>& values);
  static NodeField vector3(std::string name, std::string unit, const std::vector<double>& x,
                           const std::vector<double>& y, const std::vector<double>& z);
  static NodeField vector3(std::string name, std::string unit, const std::vector<float>& x,
                           const std::vector<float>& y, const std::vector<float>& z);
};

// Writes the fields as a .vti file. The first 3-component field becomes the active vectors,
// the first scalar field the active scalars. Throws std::invalid_argument when a field has a
// column of the wrong length or an unsupported number of components.
void write_vti(const std::filesystem::path& path, const GridGeometry& grid,
               const std::vector<NodeField>& fields, double time_s);

// A read-only view of a solute particle set (structure of arrays, positions in metres).
struct ParticleCloudView {
  index_t count = 0;
  const double* x = nullptr;
  const double* y = nullptr;
  const double* z = nullptr;
  const std::uint64_t* id = nullptr;
};

// Writes the particles at `indices` (all particles when `indices` is null) as a .vtp file.
void write_particle_cloud_vtp(const std::filesystem::path& path, const ParticleCloudView& cloud,
                              const std::vector<index_t>* indices, double time_s);

// One point array of a .vtp file: `components` values per point, float or 32-bit integer
// (exactly one of the two vectors is filled).
struct PointArray {
  std::string name;
  std::string unit;
  int components = 1;
  std::vector<float> values;
  std::vector<std::int32_t> integers;
};

// A polygonal data set in plain arrays: points (x, y, z per point) and either triangles (three
// point indices each) or, when `triangles` is empty, one vertex cell per point.
struct PolyDataArrays {
  std::vector<float> points;
  std::vector<std::int64_t> triangles;
  std::vector<PointArray> arrays;
  index_t point_count() const { return static_cast<index_t>(points.size() / 3); }
};

// Writes the data as a .vtp file; the first 3-component float array becomes the active vectors.
// Throws std::invalid_argument when an array has the wrong length or a triangle a bad index.
void write_polydata_vtp(const std::filesystem::path& path, const PolyDataArrays& data,
                        double time_s);

// A bijective 64-bit mix of a particle id (SplitMix64 finaliser): ranking ids by it gives a
// pseudo-random but reproducible order.
std::uint64_t subsample_hash(std::uint64_t id);

// Indices (ascending) of the `k` particles whose ids have the smallest subsample_hash. The
// choice depends only on the ids, so the same particles are kept at every output step as long
// as they remain in the domain. k >= count returns every index.
std::vector<index_t> select_subsample(const std::uint64_t* ids, index_t count, index_t k);

}  // namespace rwmi::io
