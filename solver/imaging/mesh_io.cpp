#include "solver/imaging/mesh_io.hpp"

#include <vtkCleanPolyData.h>
#include <vtkFillHolesFilter.h>
#include <vtkOBJReader.h>
#include <vtkPLYReader.h>
#include <vtkPLYWriter.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkQuadricDecimation.h>
#include <vtkSTLReader.h>
#include <vtkSTLWriter.h>
#include <vtkTriangleFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>

#include "solver/common/error.hpp"
#include "solver/shape/surface_mesh.hpp"

namespace rwmi {
namespace {

std::string extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string e = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

vtkSmartPointer<vtkPolyData> clean_triangles(vtkPolyData* in) {
  auto tri = vtkSmartPointer<vtkTriangleFilter>::New();
  tri->SetInputData(in);
  tri->PassVertsOff();
  tri->PassLinesOff();
  auto clean = vtkSmartPointer<vtkCleanPolyData>::New();
  clean->SetInputConnection(tri->GetOutputPort());
  clean->PointMergingOn();
  clean->SetTolerance(0.0);
  clean->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(clean->GetOutput());
  return out;
}

}  // namespace

vtkSmartPointer<vtkPolyData> read_surface_mesh(const std::string& path) {
  if (!std::ifstream(path)) throw InputError("mesh", path, "an existing STL, PLY, OBJ or VTP file");
  const std::string ext = extension(path);
  vtkSmartPointer<vtkPolyData> raw = vtkSmartPointer<vtkPolyData>::New();
  if (ext == "stl") {
    auto r = vtkSmartPointer<vtkSTLReader>::New();
    r->SetFileName(path.c_str());
    r->Update();
    raw->ShallowCopy(r->GetOutput());
  } else if (ext == "ply") {
    auto r = vtkSmartPointer<vtkPLYReader>::New();
    r->SetFileName(path.c_str());
    r->Update();
    raw->ShallowCopy(r->GetOutput());
  } else if (ext == "obj") {
    auto r = vtkSmartPointer<vtkOBJReader>::New();
    r->SetFileName(path.c_str());
    r->Update();
    raw->ShallowCopy(r->GetOutput());
  } else if (ext == "vtp") {
    auto r = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    r->SetFileName(path.c_str());
    r->Update();
    raw->ShallowCopy(r->GetOutput());
  } else {
    throw InputError("mesh", path, "a file ending in .stl, .ply, .obj or .vtp");
  }
  auto mesh = clean_triangles(raw);
  if (mesh->GetNumberOfPolys() < 4) throw InputError("mesh", path, "a mesh with triangles");
  return mesh;
}

void write_surface_mesh(const std::string& path, vtkPolyData* mesh) {
  const std::string ext = extension(path);
  const std::string tmp = path + ".tmp." + ext;  // some writers insist on the extension
  int ok = 0;
  if (ext == "vtp") {
    auto w = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    w->SetFileName(tmp.c_str());
    w->SetInputData(mesh);
    w->SetDataModeToAppended();
    w->EncodeAppendedDataOff();
    w->SetHeaderTypeToUInt64();
    w->SetCompressorTypeToLZ4();
    ok = w->Write();
  } else if (ext == "ply") {
    auto w = vtkSmartPointer<vtkPLYWriter>::New();
    w->SetFileName(tmp.c_str());
    w->SetInputData(mesh);
    w->SetFileTypeToBinary();
    ok = w->Write();
  } else if (ext == "stl") {
    auto w = vtkSmartPointer<vtkSTLWriter>::New();
    w->SetFileName(tmp.c_str());
    w->SetInputData(mesh);
    w->SetFileTypeToBinary();
    ok = w->Write();
  } else {
    throw InputError("output", path, "a file ending in .vtp, .ply or .stl");
  }
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0)
    throw InputError("output", path, "a writable path");
}

vtkSmartPointer<vtkPolyData> repair_surface_mesh(vtkPolyData* mesh, MeshRepair* report,
                                                 double max_hole_size, long target_triangles) {
  vtkSmartPointer<vtkPolyData> m = clean_triangles(mesh);
  MeshRepair r;
  r.boundary_edges_before = mesh_topology(m).boundary_edges;
  if (r.boundary_edges_before > 0) {
    double b[6];
    m->GetBounds(b);
    const double size = std::max({b[1] - b[0], b[3] - b[2], b[5] - b[4]});
    auto fill = vtkSmartPointer<vtkFillHolesFilter>::New();
    fill->SetInputData(m);
    fill->SetHoleSize(max_hole_size > 0.0 ? max_hole_size : 10.0 * size);
    fill->Update();
    const long before = m->GetNumberOfPolys();
    m = clean_triangles(fill->GetOutput());
    r.holes_filled = m->GetNumberOfPolys() > before;
  }
  if (target_triangles > 0 && m->GetNumberOfPolys() > target_triangles) {
    auto dec = vtkSmartPointer<vtkQuadricDecimation>::New();
    dec->SetInputData(m);
    dec->SetTargetReduction(1.0 - static_cast<double>(target_triangles) / m->GetNumberOfPolys());
    dec->VolumePreservationOn();
    dec->Update();
    m = clean_triangles(dec->GetOutput());
  }
  // Consistent outward orientation.
  auto normals = vtkSmartPointer<vtkPolyDataNormals>::New();
  normals->SetInputData(m);
  normals->ConsistencyOn();
  normals->AutoOrientNormalsOn();
  normals->SplittingOff();
  normals->ComputePointNormalsOn();
  normals->Update();
  m = vtkSmartPointer<vtkPolyData>::New();
  m->ShallowCopy(normals->GetOutput());
  r.boundary_edges_after = mesh_topology(m).boundary_edges;
  if (report) *report = r;
  return m;
}

}  // namespace rwmi
