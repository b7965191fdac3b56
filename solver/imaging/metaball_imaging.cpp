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
#include <vector>

#include "solver/common/error.hpp"
#include "solver/common/rng.hpp"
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

// The input mesh moved so that its centroid is at the origin and its volume-equivalent
// diameter is 1, with a distance function to it (negative inside) and its bounds.
struct NormalisedMesh {
  std::vector<Triangle> triangles;  // outward-oriented
  Vec3 centroid = Vec3::Zero();     // of the input mesh, in its frame
  double volume = 0.0;              // of the input mesh
  double diameter = 0.0;            // volume-equivalent diameter of the input mesh
  vtkSmartPointer<vtkPolyData> poly;
  vtkSmartPointer<vtkImplicitPolyDataDistance> distance;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  // bounds of the normalised mesh

  double distance_to(const Vec3& x) const {
    double p[3] = {x.x(), x.y(), x.z()};
    return distance->EvaluateFunction(p);
  }
};

vtkSmartPointer<vtkPolyData> polydata_of(const std::vector<Triangle>& tris) {
  auto pts = vtkSmartPointer<vtkPoints>::New();
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  for (const Triangle& t : tris) {
    const vtkIdType ids[3] = {pts->InsertNextPoint(t.a.data()), pts->InsertNextPoint(t.b.data()),
                              pts->InsertNextPoint(t.c.data())};
    cells->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(pts);
  poly->SetPolys(cells);
  return poly;
}

// Step 1 (normalisation): outward orientation, centroid to 0, equivalent diameter to 1.
NormalisedMesh normalise_mesh(vtkPolyData* closed_mesh) {
  NormalisedMesh m;
  m.triangles = triangles_of(closed_mesh);
  volume_and_centroid(m.triangles, m.volume, m.centroid);
  if (!(std::abs(m.volume) > 0.0)) throw InputError("mesh", "zero volume", "a closed surface");
  if (m.volume < 0.0) {  // inward-oriented input: flip
    for (Triangle& t : m.triangles) std::swap(t.b, t.c);
    m.volume = -m.volume;
  }
  m.diameter = std::cbrt(6.0 * m.volume / kPi);
  for (Triangle& t : m.triangles) {
    t.a = (t.a - m.centroid) / m.diameter;
    t.b = (t.b - m.centroid) / m.diameter;
    t.c = (t.c - m.centroid) / m.diameter;
  }
  m.poly = polydata_of(m.triangles);
  m.distance = vtkSmartPointer<vtkImplicitPolyDataDistance>::New();
  m.distance->SetInput(m.poly);  // negative inside
  double b[6];
  m.poly->GetBounds(b);
  m.lo = Vec3(b[0], b[2], b[4]);
  m.hi = Vec3(b[1], b[3], b[5]);
  return m;
}

// Area-uniform surface samples with their facet normals. Sample s draws its triangle and its
// barycentric point from the counter RNG keyed by (seed, s), so the samples do not depend on
// the standard library.
void sample_mesh_surface(const std::vector<Triangle>& tris, int samples, unsigned seed,
                         std::vector<Vec3>& points, std::vector<Vec3>& normals) {
  std::vector<double> cumulative(tris.size());
  double area = 0.0;
  for (std::size_t i = 0; i < tris.size(); ++i) {
    area += 0.5 * (tris[i].b - tris[i].a).cross(tris[i].c - tris[i].a).norm();
    cumulative[i] = area;
  }
  for (int s = 0; s < samples; ++s) {
    const auto w = philox_words(seed, static_cast<std::uint64_t>(s), 0);
    const double pick = unit_closed_open(w[0]) * area;
    const std::size_t i = std::min<std::size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
        tris.size() - 1);
    double r1 = unit_closed_open(w[1]), r2 = unit_closed_open(w[2]);
    if (r1 + r2 > 1.0) r1 = 1.0 - r1, r2 = 1.0 - r2;  // fold into the triangle
    const Triangle& t = tris[i];
    points.push_back(t.a + r1 * (t.b - t.a) + r2 * (t.c - t.a));
    normals.push_back((t.b - t.a).cross(t.c - t.a).normalized());
  }
}

// Interior samples: centres of a grid of `cells` cells across the longest side that lie
// deeper than half a cell inside the mesh.
std::vector<Vec3> interior_grid_points(const NormalisedMesh& mesh, int cells) {
  const double h = (mesh.hi - mesh.lo).maxCoeff() / cells;
  std::vector<Vec3> interior;
  for (double z = mesh.lo.z() + 0.5 * h; z < mesh.hi.z(); z += h)
    for (double y = mesh.lo.y() + 0.5 * h; y < mesh.hi.y(); y += h)
      for (double x = mesh.lo.x() + 0.5 * h; x < mesh.hi.x(); x += h)
        if (mesh.distance_to(Vec3(x, y, z)) < -0.5 * h) interior.emplace_back(x, y, z);
  return interior;
}

// Step 2 (principal contour by sphere clustering): k-means of the interior points; each
// cluster mean becomes a control point with k = (inscribed radius)², then all weights shrink
// by one factor so that the overlapping balls have the mesh's volume (π/6 at D_eq = 1).
Metaball sphere_clustering(const NormalisedMesh& mesh, const std::vector<Vec3>& interior,
                           int control_points) {
  std::vector<Vec3> cps;
  std::vector<double> ks;
  for (const Vec3& c : kmeans(interior, control_points, 25)) {
    const double r = -mesh.distance_to(c);
    if (r > 0.0) cps.push_back(c), ks.push_back(r * r);
  }
  if (cps.empty()) cps.push_back(Vec3::Zero()), ks.push_back(0.25);
  return match_volume(Metaball(cps, ks), kPi / 6.0, 1e-3, 1.0);
}

// Constraints of the refinement: the interior grid must stay inside (no voids); points 3% of
// D_eq off the surface on either side (where the mesh is thicker than 2%) and grid points
// (spacing 5% of D_eq) of a box 60% larger than the mesh's that are farther than 2% of D_eq
// from it must stay on their side.
void add_fit_constraints(const NormalisedMesh& mesh, const std::vector<Vec3>& interior,
                         const std::vector<Vec3>& surface, const std::vector<Vec3>& normals,
                         FitOptions& fit) {
  fit.inside_points = interior;
  for (std::size_t p = 0; p < surface.size(); p += 2) {
    for (double off : {0.03, -0.03}) {
      const Vec3 x = surface[p] + off * normals[p];
      const double d = mesh.distance_to(x);
      if (off > 0 && d > 0.02) fit.outside_points.push_back(x);
      if (off < 0 && d < -0.02) fit.inside_points.push_back(x);
    }
  }
  const Vec3 c = 0.5 * (mesh.lo + mesh.hi), half = 0.8 * (mesh.hi - mesh.lo);
  const double spacing = 0.05;
  const int ni = static_cast<int>(2 * half.x() / spacing),
            nj = static_cast<int>(2 * half.y() / spacing),
            nk = static_cast<int>(2 * half.z() / spacing);
  for (int k = 0; k <= nk; ++k)
    for (int j = 0; j <= nj; ++j)
      for (int i = 0; i <= ni; ++i) {
        const Vec3 x = c - half + spacing * Vec3(i, j, k);
        if (mesh.distance_to(x) > 0.02) fit.outside_points.push_back(x);
      }
}

// True when the straight path from control point i to its nearest neighbour stays inside.
bool connected_to_nearest(const Metaball& shape, std::size_t i) {
  std::size_t nearest = i;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < shape.size(); ++j)
    if (j != i && (shape.centre(j) - shape.centre(i)).norm() < best)
      best = (shape.centre(j) - shape.centre(i)).norm(), nearest = j;
  bool connected = true;
  for (int q = 1; q < 20 && nearest != i; ++q)
    connected = connected && shape.inside(shape.centre(i) +
                                          (q / 20.0) * (shape.centre(nearest) - shape.centre(i)));
  return connected;
}

// Detached islands: a control point whose straight path to its nearest neighbour leaves the
// solid carries a separate blob; drop such points and refit briefly.
void drop_detached_points(Metaball& shape, const std::vector<Vec3>& surface,
                          const FitOptions& fit) {
  std::vector<Vec3> keep_c;
  std::vector<double> keep_k;
  for (std::size_t i = 0; i < shape.size(); ++i)
    if (connected_to_nearest(shape, i))
      keep_c.push_back(shape.centre(i)), keep_k.push_back(shape.weight(i));
  if (keep_c.empty() || keep_c.size() == shape.size()) return;
  shape = Metaball(keep_c, keep_k);
  FitOptions brief = fit;
  brief.max_iterations = 20;
  fit_metaball(shape, surface, brief);
}

// Mean |distance| between the shape and the mesh, both ways, on a subset (every third mesh
// sample, 500 directions on the shape).
double two_way_mean_distance(const Metaball& shape, const NormalisedMesh& mesh,
                             const std::vector<Vec3>& surface) {
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t p = 0; p < surface.size(); p += 3)
    sum += std::abs(signed_distance(shape, surface[p])), ++count;
  for (const SurfaceSample& s : sample_surface(shape, 500))
    sum += std::abs(mesh.distance_to(s.point)), ++count;
  return sum / count;
}

// Pruning: a control point whose removal does not worsen the two-way mean surface distance
// (by more than 0.5%) carries a blob, a void or nothing; drop it.
void prune_redundant_points(Metaball& shape, const NormalisedMesh& mesh,
                            const std::vector<Vec3>& surface) {
  double current = two_way_mean_distance(shape, mesh, surface);
  for (std::size_t i = shape.size(); i-- > 0 && shape.size() > 1;) {
    std::vector<Vec3> c = shape.centres();
    std::vector<double> k = shape.weights();
    c.erase(c.begin() + static_cast<long>(i));
    k.erase(k.begin() + static_cast<long>(i));
    const Metaball candidate(c, k);
    const double e = two_way_mean_distance(candidate, mesh, surface);
    if (e <= 1.005 * current) shape = candidate, current = std::min(current, e);
  }
}

// Mean and max |distance| both ways (mesh samples to the shape, shape samples to the mesh), in
// units of the equivalent diameter (= 1 here).
void measure_errors(const Metaball& shape, const NormalisedMesh& mesh,
                    const std::vector<Vec3>& surface, int shape_samples, ImagingResult& result) {
  double sum = 0.0, max = 0.0;
  std::size_t count = 0;
  auto add = [&](double d) { sum += d, max = std::max(max, d), ++count; };
  for (const Vec3& s : surface) add(std::abs(signed_distance(shape, s)));
  for (const SurfaceSample& s : sample_surface(shape, shape_samples))
    add(std::abs(mesh.distance_to(s.point)));
  result.mean_distance = sum / count;
  result.max_distance = max;
}

// The normalised shape back in the mesh's frame and length unit.
Metaball to_mesh_frame(const Metaball& shape, const NormalisedMesh& mesh) {
  std::vector<Vec3> c = shape.centres();
  std::vector<double> k = shape.weights();
  for (Vec3& x : c) x = mesh.centroid + mesh.diameter * x;
  for (double& w : k) w *= mesh.diameter * mesh.diameter;
  return Metaball(c, k);
}

}  // namespace

ImagingResult metaball_imaging(vtkPolyData* closed_mesh, const ImagingOptions& options) {
  if (options.control_points < 1 || options.control_points > 400)
    throw InputError("points", std::to_string(options.control_points), "1 to 400");
  if (options.surface_samples < 1 || options.surface_samples > kMaxSurfaceSamples)
    throw InputError("samples", std::to_string(options.surface_samples),
                     "1 to " + std::to_string(kMaxSurfaceSamples) + " surface samples");
  const NormalisedMesh mesh = normalise_mesh(closed_mesh);
  std::vector<Vec3> surface, normals;
  sample_mesh_surface(mesh.triangles, options.surface_samples, options.seed, surface, normals);
  const std::vector<Vec3> interior = interior_grid_points(mesh, options.interior_grid);
  if (static_cast<int>(interior.size()) < options.control_points)
    throw InputError("points", std::to_string(options.control_points),
                     "at most " + std::to_string(interior.size()) + " for this mesh resolution");
  Metaball shape = sphere_clustering(mesh, interior, options.control_points);
  // Step 3 (refinement): positions and weights by Levenberg–Marquardt under the constraints.
  FitOptions fit;
  fit.max_iterations = options.iterations;
  add_fit_constraints(mesh, interior, surface, normals, fit);
  fit_metaball(shape, surface, fit);
  // Step 4 (clean-up), then the final volume correction: one common weight factor in
  // [1/2, 2]. Dropping detached points can remove a sizeable part of the volume with few
  // control points (8 points on the bunny lost 8.6% when the factor was limited to ±20%).
  drop_detached_points(shape, surface, fit);
  prune_redundant_points(shape, mesh, surface);
  shape = match_volume(shape, kPi / 6.0, 0.5, 2.0);
  ImagingResult result;
  result.mesh_volume = mesh.volume;
  result.equivalent_diameter = mesh.diameter;
  measure_errors(shape, mesh, surface, options.surface_samples, result);
  result.shape = to_mesh_frame(shape, mesh);
  result.shape_volume = compute_mass_properties(result.shape).volume;
  return result;
}

}  // namespace rwmi
