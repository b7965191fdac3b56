#include "solver/imaging/shape_features.hpp"

#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "solver/common/parallel.hpp"
#include "solver/shape/mass_properties.hpp"
#include "solver/shape/surface_mesh.hpp"

namespace rwmi {
namespace {

constexpr double kPi = 3.14159265358979323846;

// max_t f(q + t d): best of the feet t_i of the control points, then Newton on g'(t) = 0.
double line_maximum(const Metaball& m, const Vec3& q, const Vec3& d) {
  double best_t = 0.0, best = -1.0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const double t = (m.centre(i) - q).dot(d);
    const double g = m.value(q + t * d);
    if (g > best) best = g, best_t = t;
  }
  double t = best_t;
  for (int it = 0; it < 8; ++it) {
    const Vec3 x = q + t * d;
    const double g1 = m.gradient(x).dot(d);
    const double g2 = d.dot(m.hessian(x) * d);
    if (!(g2 < 0.0)) break;
    const double tn = t - g1 / g2;
    const double gn = m.value(q + tn * d);
    if (!(gn > best)) break;
    best = gn;
    t = tn;
  }
  return best;
}

Vec3 any_perpendicular(const Vec3& d) {
  const Vec3 a = std::abs(d.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return d.cross(a).normalized();
}

}  // namespace

Silhouette projected_silhouette(const Metaball& shape, const Vec3& direction, int grid) {
  const Vec3 d = direction.normalized();
  const Vec3 e1 = any_perpendicular(d), e2 = d.cross(e1);
  const Vec3 c = shape.bounding_centre();
  const double half = shape.bounding_radius() * 1.05;
  const double h = 2.0 * half / grid;
  const int nn = grid + 1;
  std::vector<double> s(static_cast<std::size_t>(nn) * nn);
  for_each_index(static_cast<index_t>(nn) * nn, [&](index_t id) {
    const int i = static_cast<int>(id % nn), j = static_cast<int>(id / nn);
    const Vec3 q = c + (-half + i * h) * e1 + (-half + j * h) * e2;
    const double fmax = std::min(line_maximum(shape, q, d), 1e12);
    s[id] = 1.0 - 1.0 / std::sqrt(fmax);  // > 0 inside the silhouette
  });
  auto at = [&](int i, int j) { return s[static_cast<std::size_t>(j) * nn + i]; };
  double area2 = 0.0, perimeter = 0.0;
  for (int j = 0; j < grid; ++j) {
    for (int i = 0; i < grid; ++i) {
      // Corners counter-clockwise; edge e goes corner e -> corner e+1.
      const std::array<double, 4> v = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
      const std::array<Eigen::Vector2d, 4> p = {Eigen::Vector2d(i, j), Eigen::Vector2d(i + 1, j),
                                                Eigen::Vector2d(i + 1, j + 1),
                                                Eigen::Vector2d(i, j + 1)};
      std::vector<Eigen::Vector2d> exits, entries;
      std::vector<int> exit_edge, entry_edge;
      for (int e = 0; e < 4; ++e) {
        const double a = v[e], b = v[(e + 1) % 4];
        if ((a > 0.0) == (b > 0.0)) continue;
        const Eigen::Vector2d x = p[e] + (a / (a - b)) * (p[(e + 1) % 4] - p[e]);
        if (a > 0.0)
          exits.push_back(x), exit_edge.push_back(e);
        else
          entries.push_back(x), entry_edge.push_back(e);
      }
      if (exits.empty()) continue;
      // Pair each exit with its entry so that the inside lies on the left of exit -> entry.
      // Only the saddle case (two exits, two entries) has a choice: separated inside corners
      // pair each exit with the entry one edge clockwise (gap 3), connected ones (positive
      // cell centre) with the entry one edge counter-clockwise (gap 1).
      const bool connected = exits.size() == 2 && (v[0] + v[1] + v[2] + v[3]) > 0.0;
      for (std::size_t a = 0; a < exits.size(); ++a) {
        std::size_t best = 0;
        int best_gap = 99;
        for (std::size_t b = 0; b < entries.size(); ++b) {
          const int gap = (entry_edge[b] - exit_edge[a] + 4) % 4;
          const int key = connected ? gap : -gap;
          if (key < best_gap || best_gap == 99) best_gap = key, best = b;
        }
        const Eigen::Vector2d x0 = exits[a] * h, x1 = entries[best] * h;
        area2 += x0.x() * x1.y() - x1.x() * x0.y();
        perimeter += (x1 - x0).norm();
      }
    }
  }
  return {0.5 * area2, perimeter};
}

// A_m: coarse hemisphere scan, then pattern search in (θ, φ) around the best directions.
Vec3 max_projection_direction(const Metaball& shape, const ShapeFeatureOptions& options) {
  const int nd = options.coarse_directions;
  std::vector<double> coarse(static_cast<std::size_t>(nd));
  std::vector<Vec3> dirs(static_cast<std::size_t>(nd));
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < nd; ++i) {
    const double z = 1.0 - (i + 0.5) / nd;  // upper hemisphere: d and −d project alike
    const double r = std::sqrt(1.0 - z * z);
    dirs[i] = Vec3(r * std::cos(golden * i), r * std::sin(golden * i), z);
    coarse[i] = projected_silhouette(shape, dirs[i], options.coarse_grid).area;
  }
  std::vector<int> order(static_cast<std::size_t>(nd));
  for (int i = 0; i < nd; ++i) order[i] = i;
  std::partial_sort(order.begin(), order.begin() + std::min(options.starts, nd), order.end(),
                    [&](int a, int b) { return coarse[a] > coarse[b]; });
  double best_area = -1.0;
  Vec3 best_dir = dirs[order[0]];
  for (int start = 0; start < std::min(options.starts, nd); ++start) {
    // Pattern search in a tangent frame (u, v) at the coarse direction: unlike (θ, φ) it has
    // no pole, where φ steps barely move the direction and raster noise kept the search
    // wandering (a flat particle seen along its pole took 14 s). Moves must gain 1e-6 of the
    // area (raster noise on a flat maximum is below that) and are capped at 8 per step size.
    const Vec3 d0 = dirs[order[start]];
    const Vec3 u = any_perpendicular(d0), v = d0.cross(u);
    auto direction = [&](double a, double b) { return (d0 + a * u + b * v).normalized(); };
    double a0 = 0.0, b0 = 0.0;
    double area = projected_silhouette(shape, d0, options.fine_grid).area;
    for (double step = 0.12; step > 3e-3; step *= 0.5) {
      bool moved = true;
      for (int moves = 0; moved && moves < 8; ++moves) {
        moved = false;
        const double cand[4][2] = {
            {a0 + step, b0}, {a0 - step, b0}, {a0, b0 + step}, {a0, b0 - step}};
        for (const auto& c : cand) {
          const double a =
              projected_silhouette(shape, direction(c[0], c[1]), options.fine_grid).area;
          if (a > area * (1.0 + 1e-6)) {
            area = a;
            a0 = c[0];
            b0 = c[1];
            moved = true;
          }
        }
      }
    }
    if (area > best_area) best_area = area, best_dir = direction(a0, b0);
  }
  return best_dir;
}

ShapeFeatures compute_shape_features(const Metaball& shape, const ShapeFeatureOptions& options) {
  ShapeFeatures out;
  const MassProperties mp = compute_mass_properties(shape);
  out.volume = mp.volume;
  SurfaceMeshOptions mesh_options;
  mesh_options.cells_per_axis = options.mesh_cells;
  const auto mesh = metaball_surface_mesh(shape, mesh_options);
  out.surface_area = mesh_area(mesh);
  // Extents along the principal axes from the (projected) mesh vertices.
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  vtkPoints* pts = mesh->GetPoints();
  for (vtkIdType p = 0; p < pts->GetNumberOfPoints(); ++p) {
    double x[3];
    pts->GetPoint(p, x);
    const Vec3 y = mp.principal_axes.transpose() * Vec3(x[0], x[1], x[2]);
    lo = lo.cwiseMin(y);
    hi = hi.cwiseMax(y);
  }
  Vec3 lengths = hi - lo;
  std::sort(lengths.data(), lengths.data() + 3);
  out.axis_lengths = lengths;
  const Vec3 best_dir = max_projection_direction(shape, options);
  const Silhouette sil = projected_silhouette(shape, best_dir, options.fine_grid);
  out.max_projected_area = sil.area;
  out.projected_perimeter = sil.perimeter;
  out.max_projection_direction = best_dir;
  out.nominal_diameter = std::cbrt(6.0 * out.volume / kPi);
  out.surface_equivalent_diameter = std::sqrt(4.0 * out.max_projected_area / kPi);
  out.sphericity = kPi * out.nominal_diameter * out.nominal_diameter / out.surface_area;
  out.circularity = kPi * out.surface_equivalent_diameter / out.projected_perimeter;
  out.dns = out.nominal_diameter / out.surface_equivalent_diameter;
  out.csf = lengths[0] / std::sqrt(lengths[1] * lengths[2]);
  return out;
}

}  // namespace rwmi
