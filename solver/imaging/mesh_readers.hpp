#pragma once
// rwmi's own readers of surface-mesh files (STL ascii/binary, PLY ascii/binary, OBJ): every
// header and count is checked against the file's size before anything is allocated, every
// face index against the vertex count and every coordinate for finiteness, so a malformed or
// hostile file gives one rwmi::InputError (never a crash inside a third-party parser, nor a
// log line). The result is plain arrays; mesh_io.cpp turns them into vtkPolyData.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace rwmi {

struct MeshArrays {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<std::int64_t>> faces;  // polygons, each >= 3 vertex indices
};

// `format` is "stl", "ply" or "obj"; `bytes` the whole file; `key` names the file in errors.
MeshArrays parse_mesh_bytes(const std::string& bytes, const std::string& format,
                            const std::string& key);

// VTK XML PolyData (.vtp): checks that `bytes` start like a VTKFile of type PolyData before
// VTK's XML reader sees them; InputError otherwise.
void check_vtp_header(const std::string& bytes, const std::string& key);

}  // namespace rwmi
