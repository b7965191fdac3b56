#include "solver/shape/surface_mesh.hpp"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkDoubleArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkReverseSense.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "solver/common/parallel.hpp"

namespace rwmi {

namespace {

// f on a grid of spacing h over the AABB padded by two cells on every side (so the solid
// stays clear of the boundary and the contour is closed).
vtkSmartPointer<vtkImageData> sampled_values(const Metaball& shape, double h) {
  const Aabb box = shape.aabb();
  const Vec3 lo = box.lo - Vec3::Constant(2.0 * h);
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = static_cast<int>(std::ceil(box.extent()[a] / h)) + 5;
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n[0], n[1], n[2]);
  image->SetOrigin(lo.x(), lo.y(), lo.z());
  image->SetSpacing(h, h, h);
  auto values = vtkSmartPointer<vtkDoubleArray>::New();
  values->SetName("f");
  const index_t total = static_cast<index_t>(n[0]) * n[1] * n[2];
  values->SetNumberOfTuples(total);
  double* v = values->GetPointer(0);
  for_each_index(total, [&](index_t id) {
    const index_t i = id % n[0], j = (id / n[0]) % n[1],
                  k = id / (static_cast<index_t>(n[0]) * n[1]);
    // f is capped so that points at a control point do not give inf into the contouring.
    v[id] = std::min(shape.value(lo + h * Vec3(i, j, k)), 1e6);
  });
  image->GetPointData()->SetScalars(values);
  return image;
}

vtkSmartPointer<vtkPolyData> iso_surface(vtkImageData* image) {
  auto contour = vtkSmartPointer<vtkFlyingEdges3D>::New();
  contour->SetInputData(image);
  contour->SetValue(0, 1.0);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  contour->Update();
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->ShallowCopy(contour->GetOutput());
  return mesh;
}

// Vertices onto f = 1 (when `project`) and outward normals −∇f/|∇f| at them.
void project_and_set_normals(vtkPolyData* mesh, const Metaball& shape, double h, bool project) {
  vtkPoints* pts = mesh->GetPoints();
  auto normals = vtkSmartPointer<vtkDoubleArray>::New();
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  const index_t np = pts ? pts->GetNumberOfPoints() : 0;
  normals->SetNumberOfTuples(np);
  for_each_index(np, [&](index_t p) {
    double x[3];
    pts->GetPoint(p, x);
    Vec3 q(x[0], x[1], x[2]);
    if (project) {
      // Flying-edges vertices lie within one cell of the surface: limit steps to h.
      const SurfaceProjection s = shape.project_to_surface(q, 1e-12, 50, h);
      if (s.converged && (s.point - q).norm() < 2.0 * h) q = s.point;
    }
    pts->SetPoint(p, q.data());
    const Vec3 nrm = -shape.gradient(q).normalized();
    normals->SetTuple3(p, nrm.x(), nrm.y(), nrm.z());
  });
  mesh->GetPointData()->SetNormals(normals);
}

// The mesh with triangles reversed when they enclose a negative volume (normals kept).
vtkSmartPointer<vtkPolyData> oriented_outward(vtkSmartPointer<vtkPolyData> mesh) {
  if (mesh_volume(mesh) >= 0.0) return mesh;
  auto reverse = vtkSmartPointer<vtkReverseSense>::New();
  reverse->SetInputData(mesh);
  reverse->ReverseCellsOn();
  reverse->ReverseNormalsOff();
  reverse->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(reverse->GetOutput());
  return out;
}

}  // namespace

vtkSmartPointer<vtkPolyData> metaball_surface_mesh(const Metaball& shape,
                                                   const SurfaceMeshOptions& options) {
  const double h = shape.aabb().extent().maxCoeff() / std::max(options.cells_per_axis, 4);
  auto mesh = iso_surface(sampled_values(shape, h));
  project_and_set_normals(mesh, shape, h, options.project_vertices);
  return oriented_outward(mesh);
}

vtkSmartPointer<vtkPolyData> posed_mesh(vtkPolyData* body_mesh, const Pose& pose) {
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(body_mesh);
  vtkPoints* pts = out->GetPoints();
  for (vtkIdType p = 0; pts && p < pts->GetNumberOfPoints(); ++p) {
    double x[3];
    pts->GetPoint(p, x);
    pts->SetPoint(p, pose.to_world(Vec3(x[0], x[1], x[2])).data());
  }
  if (vtkDataArray* n = out->GetPointData()->GetNormals()) {
    for (vtkIdType p = 0; p < n->GetNumberOfTuples(); ++p) {
      double x[3];
      n->GetTuple(p, x);
      const Vec3 r = pose.direction_to_world(Vec3(x[0], x[1], x[2]));
      n->SetTuple3(p, r.x(), r.y(), r.z());
    }
  }
  return out;
}

MeshTopology mesh_topology(vtkPolyData* mesh) {
  MeshTopology t;
  std::map<std::pair<vtkIdType, vtkIdType>, int> edges;
  vtkCellArray* polys = mesh->GetPolys();
  auto it = vtk::TakeSmartPointer(polys->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell()) {
    vtkIdType npts;
    const vtkIdType* ids;
    it->GetCurrentCell(npts, ids);
    ++t.triangles;
    for (vtkIdType a = 0; a < npts; ++a) {
      vtkIdType u = ids[a], w = ids[(a + 1) % npts];
      if (u > w) std::swap(u, w);
      ++edges[{u, w}];
    }
  }
  for (const auto& e : edges) {
    if (e.second == 1) ++t.boundary_edges;
    if (e.second > 2) ++t.non_manifold_edges;
  }
  t.euler_characteristic =
      mesh->GetNumberOfPoints() - static_cast<long>(edges.size()) + t.triangles;
  return t;
}

namespace {
template <class Term>
double sum_over_triangles(vtkPolyData* mesh, Term&& term) {
  double total = 0.0;
  vtkPoints* pts = mesh->GetPoints();
  auto it = vtk::TakeSmartPointer(mesh->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell()) {
    vtkIdType npts;
    const vtkIdType* ids;
    it->GetCurrentCell(npts, ids);
    double a[3], b[3];
    pts->GetPoint(ids[0], a);
    const Vec3 p0(a[0], a[1], a[2]);
    for (vtkIdType c = 1; c + 1 < npts; ++c) {  // fan for polygons
      pts->GetPoint(ids[c], a);
      pts->GetPoint(ids[c + 1], b);
      total += term(p0, Vec3(a[0], a[1], a[2]), Vec3(b[0], b[1], b[2]));
    }
  }
  return total;
}
}  // namespace

double mesh_area(vtkPolyData* mesh) {
  return sum_over_triangles(mesh, [](const Vec3& a, const Vec3& b, const Vec3& c) {
    return 0.5 * (b - a).cross(c - a).norm();
  });
}

double mesh_volume(vtkPolyData* mesh) {
  return sum_over_triangles(
      mesh, [](const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)) / 6.0; });
}

}  // namespace rwmi
