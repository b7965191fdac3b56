#include "solver/imaging/metaball_imaging.hpp"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkImplicitPolyDataDistance.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "solver/common/error.hpp"
#include "solver/shape/mass_properties.hpp"
#include "solver/shape/metaball_fit.hpp"
#include "solver/shape/surface_mesh.hpp"

namespace rwmi {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Triangle {
  Vec3 a, b, c;
};

std::vector<Triangle> triangles_of(vtkPolyData* mesh) {
  std::vector<Triangle> out;
  vtkPoints* pts = mesh->GetPoints();
  auto it = vtk::TakeSmartPointer(mesh->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell()) {
    vtkIdType n;
    const vtkIdType* ids;
    it->GetCurrentCell(n, ids);
    double p[3];
    pts->GetPoint(ids[0], p);
    const Vec3 a(p[0], p[1], p[2]);
    for (vtkIdType c = 1; c + 1 < n; ++c) {
      pts->GetPoint(ids[c], p);
      const Vec3 b(p[0], p[1], p[2]);
      pts->GetPoint(ids[c + 1], p);
      out.push_back({a, b, Vec3(p[0], p[1], p[2])});
    }
  }
  return out;
}

// Volume and centroid of a closed triangle mesh (signed tetrahedra from the origin).
void volume_and_centroid(const std::vector<Triangle>& tris, double& volume, Vec3& centroid) {
  volume = 0.0;
  centroid.setZero();
  for (const Triangle& t : tris) {
    const double v = t.a.dot(t.b.cross(t.c)) / 6.0;
    volume += v;
    centroid += v * (t.a + t.b + t.c) / 4.0;
  }
  centroid /= volume;
}

// k-means (Lloyd) with farthest-point seeding; returns the cluster means.
std::vector<Vec3> kmeans(const std::vector<Vec3>& pts, int k, int iterations) {
  std::vector<Vec3> centres{pts[0]};
  std::vector<double> d2(pts.size(), std::numeric_limits<double>::infinity());
  while (static_cast<int>(centres.size()) < k) {
    std::size_t far = 0;
    for (std::size_t p = 0; p < pts.size(); ++p) {
      d2[p] = std::min(d2[p], (pts[p] - centres.back()).squaredNorm());
      if (d2[p] > d2[far]) far = p;
    }
    centres.push_back(pts[far]);
  }
  std::vector<int> label(pts.size(), 0);
  for (int it = 0; it < iterations; ++it) {
    for (std::size_t p = 0; p < pts.size(); ++p) {
      double best = std::numeric_limits<double>::infinity();
      for (int c = 0; c < k; ++c) {
        const double d = (pts[p] - centres[c]).squaredNorm();
        if (d < best) best = d, label[p] = c;
      }
    }
    std::vector<Vec3> sum(k, Vec3::Zero());
    std::vector<int> count(k, 0);
    for (std::size_t p = 0; p < pts.size(); ++p) sum[label[p]] += pts[p], ++count[label[p]];
    for (int c = 0; c < k; ++c)
      if (count[c] > 0) centres[c] = sum[c] / count[c];
  }
  return centres;
}

// The shape with all weights multiplied by one factor in [lo, hi] so that its volume is
// `volume` (bisection in log of the factor; the volume grows monotonically with it).
Metaball match_volume(const Metaball& shape, double volume, double lo, double hi) {
  const MassIntegrationOptions coarse{32, 64, 128};
  const std::vector<Vec3> c = shape.centres();
  const std::vector<double> k0 = shape.weights();
  auto with_factor = [&](double a) {
    std::vector<double> k = k0;
    for (double& w : k) w *= a;
    return Metaball(c, k);
  };
  for (int it = 0; it < 30; ++it) {
    const double mid = std::sqrt(lo * hi);
    (compute_mass_properties(with_factor(mid), 1.0, coarse).volume > volume ? hi : lo) = mid;
  }
  return with_factor(std::sqrt(lo * hi));
}

}  // namespace

ImagingResult metaball_imaging(vtkPolyData* closed_mesh, const ImagingOptions& options) {
  if (options.control_points < 1 || options.control_points > 400)
    throw InputError("points", std::to_string(options.control_points), "1 to 400");
  std::vector<Triangle> tris = triangles_of(closed_mesh);
  double volume;
  Vec3 centroid;
  volume_and_centroid(tris, volume, centroid);
  if (!(std::abs(volume) > 0.0)) throw InputError("mesh", "zero volume", "a closed surface");
  if (volume < 0.0) {  // inward-oriented input: flip
    for (Triangle& t : tris) std::swap(t.b, t.c);
    volume = -volume;
  }
  ImagingResult result;
  result.mesh_volume = volume;
  const double diameter = std::cbrt(6.0 * volume / kPi);
  result.equivalent_diameter = diameter;
  // 1. Normalise: centroid at 0, equivalent diameter 1.
  for (Triangle& t : tris) {
    t.a = (t.a - centroid) / diameter;
    t.b = (t.b - centroid) / diameter;
    t.c = (t.c - centroid) / diameter;
  }
  auto normalised = vtkSmartPointer<vtkPolyData>::New();
  {
    auto pts = vtkSmartPointer<vtkPoints>::New();
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    for (const Triangle& t : tris) {
      const vtkIdType i0 = pts->InsertNextPoint(t.a.data());
      const vtkIdType i1 = pts->InsertNextPoint(t.b.data());
      const vtkIdType i2 = pts->InsertNextPoint(t.c.data());
      const vtkIdType ids[3] = {i0, i1, i2};
      cells->InsertNextCell(3, ids);
    }
    normalised->SetPoints(pts);
    normalised->SetPolys(cells);
  }
  auto distance = vtkSmartPointer<vtkImplicitPolyDataDistance>::New();
  distance->SetInput(normalised);  // negative inside
  // Area-uniform surface samples.
  std::mt19937_64 gen(options.seed);
  std::vector<double> cumulative(tris.size());
  double area = 0.0;
  for (std::size_t i = 0; i < tris.size(); ++i) {
    area += 0.5 * (tris[i].b - tris[i].a).cross(tris[i].c - tris[i].a).norm();
    cumulative[i] = area;
  }
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Vec3> surface, normals;
  for (int s = 0; s < options.surface_samples; ++s) {
    const double pick = u01(gen) * area;
    const std::size_t i = std::min<std::size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
        tris.size() - 1);
    double r1 = u01(gen), r2 = u01(gen);
    if (r1 + r2 > 1.0) r1 = 1.0 - r1, r2 = 1.0 - r2;
    surface.push_back(tris[i].a + r1 * (tris[i].b - tris[i].a) + r2 * (tris[i].c - tris[i].a));
    normals.push_back((tris[i].b - tris[i].a).cross(tris[i].c - tris[i].a).normalized());
  }
  // Interior samples on a grid, with their inscribed-sphere radius.
  double b[6];
  normalised->GetBounds(b);
  const double h = std::max({b[1] - b[0], b[3] - b[2], b[5] - b[4]}) / options.interior_grid;
  std::vector<Vec3> interior;
  for (double z = b[4] + 0.5 * h; z < b[5]; z += h)
    for (double y = b[2] + 0.5 * h; y < b[3]; y += h)
      for (double x = b[0] + 0.5 * h; x < b[1]; x += h) {
        double p[3] = {x, y, z};
        if (distance->EvaluateFunction(p) < -0.5 * h) interior.emplace_back(x, y, z);
      }
  if (static_cast<int>(interior.size()) < options.control_points)
    throw InputError("points", std::to_string(options.control_points),
                     "at most " + std::to_string(interior.size()) + " for this mesh resolution");
  // 2. Sphere clustering: cluster means, k = (inscribed radius)².
  const std::vector<Vec3> centres = kmeans(interior, options.control_points, 25);
  std::vector<Vec3> cps;
  std::vector<double> ks;
  for (const Vec3& c : centres) {
    double p[3] = {c.x(), c.y(), c.z()};
    const double r = -distance->EvaluateFunction(p);
    if (r > 0.0) cps.push_back(c), ks.push_back(r * r);
  }
  if (cps.empty()) cps.push_back(Vec3::Zero()), ks.push_back(0.25);
  Metaball shape(cps, ks);
  // 3. Refinement: weights (NNLS), then positions and weights (LM).
  // Overlapping balls add up: shrink all weights by one factor so the volume matches (π/6).
  shape = match_volume(shape, kPi / 6.0, 1e-3, 1.0);
  FitOptions fit;
  fit.max_iterations = options.iterations;
  // Constraints: the interior grid must stay inside (no voids); grid points (spacing 5% of
  // D_eq) of a box 60% larger than the mesh's that are farther than 2% of D_eq from it must
  // stay outside.
  fit.inside_points = interior;
  // ... and points 3% of D_eq off the surface on either side (where the mesh is thicker).
  for (std::size_t p = 0; p < surface.size(); p += 2) {
    for (double off : {0.03, -0.03}) {
      const Vec3 x = surface[p] + off * normals[p];
      double q[3] = {x.x(), x.y(), x.z()};
      const double d = distance->EvaluateFunction(q);
      if (off > 0 && d > 0.02) fit.outside_points.push_back(x);
      if (off < 0 && d < -0.02) fit.inside_points.push_back(x);
    }
  }
  {
    const Vec3 lo(b[0], b[2], b[4]), hi(b[1], b[3], b[5]);
    const Vec3 c = 0.5 * (lo + hi), half = 0.8 * (hi - lo);
    const double spacing = 0.05;
    const int ni = static_cast<int>(2 * half.x() / spacing),
              nj = static_cast<int>(2 * half.y() / spacing),
              nk = static_cast<int>(2 * half.z() / spacing);
    for (int k = 0; k <= nk; ++k)
      for (int j = 0; j <= nj; ++j)
        for (int i = 0; i <= ni; ++i) {
          const Vec3 x = c - half + spacing * Vec3(i, j, k);
          double p[3] = {x.x(), x.y(), x.z()};
          if (distance->EvaluateFunction(p) > 0.02) fit.outside_points.push_back(x);
        }
  }
  fit_metaball(shape, surface, fit);
  // Detached islands: a control point whose straight path to its nearest neighbour leaves the
  // solid carries a separate blob; drop such points and refit briefly.
  {
    std::vector<Vec3> keep_c;
    std::vector<double> keep_k;
    for (std::size_t i = 0; i < shape.size(); ++i) {
      std::size_t nearest = i;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < shape.size(); ++j)
        if (j != i && (shape.centre(j) - shape.centre(i)).norm() < best)
          best = (shape.centre(j) - shape.centre(i)).norm(), nearest = j;
      bool connected = true;
      for (int q = 1; q < 20 && nearest != i; ++q)
        connected =
            connected &&
            shape.inside(shape.centre(i) + (q / 20.0) * (shape.centre(nearest) - shape.centre(i)));
      if (connected) keep_c.push_back(shape.centre(i)), keep_k.push_back(shape.weight(i));
    }
    if (!keep_c.empty() && keep_c.size() < shape.size()) {
      shape = Metaball(keep_c, keep_k);
      fit.max_iterations = 20;
      fit_metaball(shape, surface, fit);
    }
  }
  // Pruning: a control point whose removal does not worsen the two-way mean surface distance
  // (on a 500-sample subset, by more than 0.5%) carries a blob, a void or nothing; drop it.
  {
    auto two_way_mean = [&](const Metaball& m) {
      double sum = 0.0;
      std::size_t count = 0;
      for (std::size_t p = 0; p < surface.size(); p += 3)
        sum += std::abs(signed_distance(m, surface[p])), ++count;
      for (const SurfaceSample& s : sample_surface(m, 500)) {
        double q[3] = {s.point.x(), s.point.y(), s.point.z()};
        sum += std::abs(distance->EvaluateFunction(q)), ++count;
      }
      return sum / count;
    };
    double current = two_way_mean(shape);
    for (std::size_t i = shape.size(); i-- > 0 && shape.size() > 1;) {
      std::vector<Vec3> c = shape.centres();
      std::vector<double> k = shape.weights();
      c.erase(c.begin() + static_cast<long>(i));
      k.erase(k.begin() + static_cast<long>(i));
      const Metaball candidate(c, k);
      const double e = two_way_mean(candidate);
      if (e <= 1.005 * current) shape = candidate, current = std::min(current, e);
    }
  }
  // Final volume correction: one common weight factor in [1/2, 2]. Dropping detached points
  // can remove a sizeable part of the volume with few control points (8 points on the bunny
  // lost 8.6% when the factor was limited to ±20%); the factor only scales the fitted shape.
  shape = match_volume(shape, kPi / 6.0, 0.5, 2.0);
  // Errors, both ways, in units of the equivalent diameter (= 1 here).
  double sum = 0.0, max = 0.0;
  std::size_t count = 0;
  for (const Vec3& s : surface) {
    const double d = std::abs(signed_distance(shape, s));
    sum += d, max = std::max(max, d), ++count;
  }
  for (const SurfaceSample& s : sample_surface(shape, options.surface_samples)) {
    double p[3] = {s.point.x(), s.point.y(), s.point.z()};
    const double d = std::abs(distance->EvaluateFunction(p));
    sum += d, max = std::max(max, d), ++count;
  }
  result.mean_distance = sum / count;
  result.max_distance = max;
  // Back to the mesh's frame and unit.
  std::vector<Vec3> out_c = shape.centres();
  std::vector<double> out_k = shape.weights();
  for (Vec3& c : out_c) c = centroid + diameter * c;
  for (double& k : out_k) k *= diameter * diameter;
  result.shape = Metaball(out_c, out_k);
  result.shape_volume = compute_mass_properties(result.shape).volume;
  return result;
}

}  // namespace rwmi
