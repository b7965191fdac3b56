#include "vis/metaball_mesh.hpp"

#include <vtkDoubleArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace rwmi::vis {

double metaball_value(const std::vector<Vec3>& centres, const std::vector<double>& weights,
                      const Vec3& x) {
  double f = 0.0;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const double r2 = (x - centres[i]).squaredNorm();
    f += r2 > 0.0 ? weights[i] / r2 : 1e300;
  }
  return f;
}

vtkSmartPointer<vtkPolyData> metaball_surface(const std::vector<Vec3>& centres,
                                              const std::vector<double>& weights, int resolution) {
  if (centres.empty() || centres.size() != weights.size() || resolution < 4)
    throw std::invalid_argument("metaball_surface: need matching centres/weights, resolution>=4");
  // f(x) <= sum k / min_i |x - x_i|^2, so f >= 1 needs min_i |x - x_i| <= sqrt(sum k).
  const double reach = std::sqrt(std::accumulate(weights.begin(), weights.end(), 0.0));
  Vec3 lo = centres[0], hi = centres[0];
  for (const Vec3& c : centres) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  lo.array() -= 1.05 * reach;
  hi.array() += 1.05 * reach;
  const double h = (hi - lo).maxCoeff() / (resolution - 1);
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = int(std::ceil((hi[a] - lo[a]) / h)) + 1;

  vtkNew<vtkImageData> grid;
  grid->SetDimensions(n);
  grid->SetOrigin(lo.x(), lo.y(), lo.z());
  grid->SetSpacing(h, h, h);
  vtkNew<vtkDoubleArray> f;
  f->SetName("f");
  f->SetNumberOfValues(vtkIdType(n[0]) * n[1] * n[2]);
  vtkIdType id = 0;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        f->SetValue(id++, std::min(1e6, metaball_value(centres, weights, lo + h * Vec3(i, j, k))));
  grid->GetPointData()->SetScalars(f);

  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(grid);
  contour->SetValue(0, 1.0);
  contour->ComputeNormalsOff();
  contour->ComputeScalarsOff();
  vtkNew<vtkPolyDataNormals> normals;  // consistent outward normals for shading
  normals->SetInputConnection(contour->GetOutputPort());
  normals->ConsistencyOn();
  normals->AutoOrientNormalsOn();
  normals->SplittingOff();
  normals->Update();
  auto surface = vtkSmartPointer<vtkPolyData>::New();
  surface->DeepCopy(normals->GetOutput());
  return surface;
}

}  // namespace rwmi::vis
