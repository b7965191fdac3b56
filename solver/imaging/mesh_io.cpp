#include "solver/imaging/mesh_io.hpp"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCleanPolyData.h>
#include <vtkFillHolesFilter.h>
#include <vtkPLYWriter.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkQuadricDecimation.h>
#include <vtkSTLWriter.h>
#include <vtkTriangleFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>

#include "solver/common/error.hpp"
#include "solver/common/json_text.hpp"
#include "solver/common/temporary_name.hpp"
#include "solver/imaging/mesh_readers.hpp"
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

vtkSmartPointer<vtkPolyData> to_poly_data(const MeshArrays& m) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(m.points.size()));
  for (std::size_t i = 0; i < m.points.size(); ++i)
    points->SetPoint(static_cast<vtkIdType>(i), m.points[i].data());
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  std::vector<vtkIdType> ids;
  for (const auto& face : m.faces) {
    ids.assign(face.begin(), face.end());
    polys->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->SetPoints(points);
  out->SetPolys(polys);
  return out;
}

// Every cell's point ids within the point count (VTK's filters index without checking).
bool connectivity_valid(vtkPolyData* mesh) {
  const vtkIdType n = mesh->GetNumberOfPoints();
  for (vtkCellArray* cells :
       {mesh->GetVerts(), mesh->GetLines(), mesh->GetPolys(), mesh->GetStrips()}) {
    if (!cells) continue;
    auto it = vtk::TakeSmartPointer(cells->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell()) {
      vtkIdType size = 0;
      const vtkIdType* ids = nullptr;
      it->GetCurrentCell(size, ids);
      for (vtkIdType k = 0; k < size; ++k)
        if (ids[k] < 0 || ids[k] >= n) return false;
    }
  }
  return true;
}

// VTK's XML reader after a header check, its log silenced (its errors become one rwmi message).
vtkSmartPointer<vtkPolyData> read_vtp(const std::string& bytes, const std::string& key) {
  check_vtp_header(bytes, key);
  const int warnings = vtkObject::GetGlobalWarningDisplay();
  vtkObject::GlobalWarningDisplayOff();
  auto r = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  r->ReadFromInputStringOn();
  r->SetInputString(bytes);
  r->Update();
  vtkObject::SetGlobalWarningDisplay(warnings);
  auto raw = vtkSmartPointer<vtkPolyData>::New();
  raw->ShallowCopy(r->GetOutput());
  if (r->GetErrorCode() != 0 || !connectivity_valid(raw))
    throw InputError(key, "a VTK XML PolyData file VTK cannot read, or with invalid cells",
                     "a readable VTK XML PolyData file (.vtp) whose cells index its points");
  return raw;
}

}  // namespace

vtkSmartPointer<vtkPolyData> surface_mesh_from_bytes(const std::string& bytes,
                                                     const std::string& format,
                                                     const std::string& key) {
  vtkSmartPointer<vtkPolyData> raw =
      format == "vtp" ? read_vtp(bytes, key) : to_poly_data(parse_mesh_bytes(bytes, format, key));
  auto mesh = clean_triangles(raw);
  if (mesh->GetNumberOfPolys() < 4)
    throw InputError(key, std::to_string(mesh->GetNumberOfPolys()) + " triangles",
                     "a closed surface mesh of at least 4 triangles");
  return mesh;
}

vtkSmartPointer<vtkPolyData> read_surface_mesh(const std::string& path) {
  const std::string ext = extension(path);
  if (ext != "stl" && ext != "ply" && ext != "obj" && ext != "vtp")
    throw InputError("mesh", path, "a file ending in .stl, .ply, .obj or .vtp");
  return surface_mesh_from_bytes(read_input_file(path, "mesh"), ext, "mesh " + excerpt(path, 200));
}

void write_surface_mesh(const std::string& path, vtkPolyData* mesh) {
  const std::string ext = extension(path);
  const std::string tmp = unique_temporary_path(path, "." + ext).string();  // writers want it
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
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError("output", path, "a writable path");
  }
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
