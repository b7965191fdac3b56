// rwmi's own mesh readers (solver/imaging/mesh_readers.hpp): every file VTK's writers produce
// reads back with the same triangles and volume; malformed headers, counts beyond the file,
// out-of-range indices and non-finite coordinates are one InputError each (two of them crashed
// VTK's PLY reader before: ../shared/repro/bad-input ply_x_only_segv, ply_garbage_segv).
#include <gtest/gtest.h>
#include <unistd.h>
#include <vtkPolyData.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "solver/common/error.hpp"
#include "solver/imaging/mesh_io.hpp"
#include "solver/imaging/mesh_readers.hpp"
#include "solver/shape/surface_mesh.hpp"

namespace rwmi {
namespace {

namespace fs = std::filesystem;

const char* const kTetraAsciiPly =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

// The InputError message for bytes read as `format`, or "" when they parse.
std::string refusal(const std::string& bytes, const std::string& format) {
  try {
    parse_mesh_bytes(bytes, format, "mesh m");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MeshReaders, AsciiPlyTetrahedron) {
  const MeshArrays m = parse_mesh_bytes(kTetraAsciiPly, "ply", "mesh");
  ASSERT_EQ(m.points.size(), 4u);
  ASSERT_EQ(m.faces.size(), 4u);
  EXPECT_EQ(m.points[3][2], 1.0);
  EXPECT_EQ(m.faces[3], (std::vector<std::int64_t>{1, 2, 3}));
  // Closed tetrahedron of volume 1/6 through the whole path (vtkPolyData, cleaning).
  EXPECT_NEAR(std::abs(mesh_volume(surface_mesh_from_bytes(kTetraAsciiPly, "ply", "m"))), 1.0 / 6.0,
              1e-12);
}

TEST(MeshReaders, EveryWrittenFormatReadsBack) {
  const Metaball ball({Vec3(0, 0, 0), Vec3(1.0, 0, 0)}, {0.5, 0.5});
  const auto mesh = metaball_surface_mesh(ball, {24, true});
  const fs::path dir = fs::temp_directory_path() /
                       ("rwmi_mesh_readers_" + std::to_string(static_cast<long>(getpid())));
  fs::create_directories(dir);
  for (const char* ext : {"vtp", "ply", "stl"}) {
    SCOPED_TRACE(ext);
    const std::string path = (dir / (std::string("m.") + ext)).string();
    write_surface_mesh(path, mesh);
    const auto back = read_surface_mesh(path);
    EXPECT_EQ(back->GetNumberOfPolys(), mesh->GetNumberOfPolys());
    EXPECT_NEAR(mesh_volume(back), mesh_volume(mesh), 1e-5);  // float32 coordinates
  }
  fs::remove_all(dir);
}

TEST(MeshReaders, ObjWithRelativeIndicesAndSlashes) {
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nf 1/1/1 3//1 2\nf -4 -3 -1\nf 1 4 3\nf 2 3 "
      "4\n";
  const MeshArrays m = parse_mesh_bytes(obj, "obj", "mesh");
  ASSERT_EQ(m.faces.size(), 4u);
  EXPECT_EQ(m.faces[0], (std::vector<std::int64_t>{0, 2, 1}));
  EXPECT_EQ(m.faces[1], (std::vector<std::int64_t>{0, 1, 3}));
  EXPECT_NE(refusal("v 0 0 0\nf 1 2 3\n", "obj").find("index 1"), std::string::npos);
  EXPECT_NE(refusal("v 0 0 nan\n", "obj"), "");
}

TEST(MeshReaders, PlyReproducersAreRefusedClearly) {
  // Only x per vertex (VTK's reader crashed on the missing y).
  const std::string x_only =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n";
  EXPECT_NE(refusal(x_only, "ply").find("without y"), std::string::npos);
  // 999999999 vertices announced in a few hundred bytes of binary.
  std::string garbage =
      "ply\nformat binary_little_endian 1.0\nelement vertex 999999999\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  garbage += std::string(300, '\x5e');
  EXPECT_NE(refusal(garbage, "ply").find("999999999 rows"), std::string::npos);
}

TEST(MeshReaders, PlyFaultsAreRefused) {
  std::string bad_index = kTetraAsciiPly;
  bad_index.replace(bad_index.rfind("3 1 2 3"), 7, "3 1 2 9");
  EXPECT_NE(refusal(bad_index, "ply").find("vertex index 9"), std::string::npos);
  std::string short_body = kTetraAsciiPly;
  short_body.resize(short_body.size() - 10);
  EXPECT_NE(refusal(short_body, "ply"), "");
  EXPECT_NE(refusal("ply\nformat xml 1.0\nend_header\n", "ply").find("format"), std::string::npos);
  EXPECT_NE(refusal("ply\nformat ascii 1.0\nelement vertex -3\nend_header\n", "ply"), "");
  EXPECT_NE(refusal("ply\nformat ascii 1.0\nproperty float x\nend_header\n", "ply"), "");
  EXPECT_NE(refusal("PLY nope", "ply"), "");
  std::string huge_list = kTetraAsciiPly;
  huge_list.replace(huge_list.rfind("3 1 2 3"), 7, "200000000 1 2 3");
  EXPECT_NE(refusal(huge_list, "ply").find("list of"), std::string::npos);
}

TEST(MeshReaders, BinaryPlyBothEndians) {
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (bool big : {false, true}) {
    std::string bytes = std::string("ply\nformat binary_") + (big ? "big" : "little") +
                        "_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                        "property float z\nelement face 4\nproperty list uchar int "
                        "vertex_indices\nend_header\n";
    auto put = [&](const void* v, std::size_t n) {
      std::string raw(static_cast<const char*>(v), n);
      if (big) raw = std::string(raw.rbegin(), raw.rend());
      bytes += raw;
    };
    for (const auto& q : p)
      for (float c : q) put(&c, 4);
    for (const auto& t : f) {
      bytes += '\x03';
      for (int i : t) put(&i, 4);
    }
    const MeshArrays m = parse_mesh_bytes(bytes, "ply", "mesh");
    ASSERT_EQ(m.faces.size(), 4u) << big;
    EXPECT_EQ(m.points[2][1], 1.0);
    EXPECT_EQ(m.faces[3], (std::vector<std::int64_t>{1, 2, 3}));
  }
}

TEST(MeshReaders, StlFaults) {
  EXPECT_NE(refusal("", "stl").find("0 bytes"), std::string::npos);  // empty.stl: VTK log noise
  std::string header(84, '\0');
  const std::uint32_t n = 1000;
  std::memcpy(&header[80], &n, 4);
  EXPECT_NE(refusal(header, "stl").find("84 + 50 x"), std::string::npos);
  EXPECT_NE(refusal("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n", "stl"),
            "");
  EXPECT_NE(refusal("solid t\nvertex 0 0 0\n", "stl"), "");
}

TEST(MeshReaders, VtpHeaderAndCellsAreChecked) {
  EXPECT_THROW(check_vtp_header("<?xml version=\"1.0\"?><VTKFile type=\"ImageData\">", "m"),
               InputError);
  EXPECT_THROW(check_vtp_header("garbage", "m"), InputError);
  const std::string vtp =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt64\"><PolyData><Piece NumberOfPoints=\"4\" "
      "NumberOfPolys=\"4\"><Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" "
      "format=\"ascii\">0 0 0 1 0 0 0 1 0 0 0 1</DataArray></Points><Polys><DataArray "
      "type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 2 1 0 1 3 0 3 2 1 2 INDEX"
      "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">3 6 9 12"
      "</DataArray></Polys></Piece></PolyData></VTKFile>\n";
  std::string good = vtp, bad = vtp;
  good.replace(good.find("INDEX"), 5, "3");
  bad.replace(bad.find("INDEX"), 5, "7");
  EXPECT_EQ(surface_mesh_from_bytes(good, "vtp", "m")->GetNumberOfPolys(), 4);
  EXPECT_THROW(surface_mesh_from_bytes(bad, "vtp", "m"), InputError);
}

}  // namespace
}  // namespace rwmi
