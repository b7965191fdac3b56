#include "tests/regression_image/scenes.hpp"

#include <vtkImageData.h>

#include <cmath>
#include <vector>

#include "solver/common/rng.hpp"
#include "solver/shape/surface_mesh.hpp"
#include "vis/chart.hpp"
#include "vis/snapshot.hpp"

namespace rwmi::regression {
namespace {

// Eq. 31: C(x, t) = M / (4 pi D t)^{3/2} exp(-|x - x0|^2 / (4 D t)).
double point_source(const Vec3& x, const Vec3& x0, double mass, double diffusion, double t) {
  return mass / std::pow(4.0 * M_PI * diffusion * t, 1.5) *
         std::exp(-(x - x0).squaredNorm() / (4.0 * diffusion * t));
}

}  // namespace

vtkSmartPointer<vtkImageData> gaussian_isosurface_scene(bool altered) {
  vis::GridGeometry grid{{40, 40, 40}, Vec3::Zero(), 0.1 / 40};
  RenderSettings s;
  s.width = 480;
  s.height = 360;
  s.isosurface.levels =
      altered ? std::vector<double>{0.15, 0.45, 0.8} : std::vector<double>{0.1, 0.3, 0.6};
  s.slice.field = SliceField::kConcentration;
  s.slice.axis = 1;
  s.slice.position = 0.75;
  s.camera.preset = CameraPreset::kIso;
  vis::SnapshotRenderer renderer(s, grid, "unused");
  // Off-centre source so that the picture is not symmetric.
  const Vec3 x0(0.045, 0.05, 0.055);
  const double diffusion = 1e-3, t = 0.1;
  std::vector<float> c(grid.node_count());  // float field: exercises the float wrapper
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i)
        c[i + 40 * (j + 40 * k)] = float(point_source(
            grid.lo + grid.dx * Vec3(i + 0.5, j + 0.5, k + 0.5), x0, 1.0, diffusion, t));
  vis::Frame frame;
  frame.step = 500;
  frame.time = t;
  frame.concentration = c;
  return renderer.render(frame);
}

vtkSmartPointer<vtkImageData> metaball_particle_scene(bool altered) {
  vis::GridGeometry grid{{20, 20, 30}, Vec3::Zero(), 0.002};
  RenderSettings s;
  s.width = 400;
  s.height = 400;
  s.background = {1.0, 1.0, 1.0};
  s.particle_color = {0.8, 0.35, 0.3};
  s.point_size = 3.0;
  s.camera.preset = CameraPreset::kFront;
  s.camera.zoom = 1.2;
  vis::SnapshotRenderer renderer(s, grid, "unused");
  // Three control points along x, weights in m^2 (f = sum k / r^2 = 1 on the surface).
  const std::vector<Vec3> centres = {{-0.006, 0, 0}, {0, 0, 0.002}, {0.007, 0, -0.001}};
  const std::vector<double> weights = {2.5e-5, 3.0e-5, 1.5e-5};
  renderer.add_body(
      renderer.add_shape(metaball_surface_mesh(Metaball(centres, weights), {40, true})));

  std::vector<double> x, y, z;  // a helix of solute points around the particle
  for (int i = 0; i < 600; ++i) {
    const double a = 0.06 * i;
    x.push_back(0.02 + 0.015 * std::cos(a));
    y.push_back(0.02 + 0.015 * std::sin(a));
    z.push_back(0.005 + 0.05 * i / 600.0);
  }
  vis::Frame frame;
  frame.step = 7;
  frame.time = 0.0125;
  frame.solute = {x.data(), y.data(), z.data(), x.size()};
  const double angle = (altered ? 45.0 : 30.0) * M_PI / 180.0;
  frame.body_poses = {
      {Vec3(0.02, 0.02, 0.03), Eigen::Quaterniond(Eigen::AngleAxisd(angle, Vec3(0, 1, 0)))}};
  return renderer.render(frame);
}

vtkSmartPointer<vtkImageData> profile_chart_scene(bool altered) {
  // Profiles along x through a point source: Eq. 31 (no flow) and Eq. 34 (u = 1 m/s along x),
  // analytic curves and deterministic "sampled" points (Philox normals, fixed seed).
  const double diffusion = 1e-3, t = 0.02, u = 1.0, dx = 0.002;
  const int bins = 50;
  vis::ChartSpec chart;
  chart.title = "Point source, t = 0.02 s";
  chart.x_label = "x - x0 [m]";
  chart.y_label = "C / C_max(Eq. 31)";
  chart.width = 640;
  chart.height = 420;
  std::vector<double> xs, eq31, eq34;
  const double sigma2 = 2.0 * diffusion * t;
  for (int b = 0; b < bins; ++b) {
    const double x = (b + 0.5 - bins / 2) * dx;
    xs.push_back(x);
    eq31.push_back(std::exp(-x * x / (2 * sigma2)));
    eq34.push_back(std::exp(-(x - u * t) * (x - u * t) / (2 * sigma2)));
  }
  // 1D histogram of x of 20000 walkers, scaled to the analytic peak density.
  std::vector<double> counts(bins, 0.0);
  const int walkers = 20000;
  for (int p = 0; p < walkers; ++p) {
    const auto z = counter_normals3(12345u, std::uint64_t(p), 0u);
    const double x = z[0] * std::sqrt(sigma2);
    const int b = int(std::floor(x / dx + bins / 2));
    if (b >= 0 && b < bins) counts[b] += 1.0;
  }
  const double peak_density = walkers * dx / std::sqrt(2 * M_PI * sigma2);
  std::vector<double> sampled;
  for (double n : counts) sampled.push_back(n / peak_density);
  auto add = [&](const char* name, const std::vector<double>& y, vis::SeriesStyle style) {
    vis::Series series;
    series.name = name;
    series.x = xs;
    series.y = y;
    series.style = style;
    chart.series.push_back(series);
  };
  add("Eq. 31 (u = 0)", eq31, vis::SeriesStyle::kLine);
  add("sampled (u = 0)", sampled, vis::SeriesStyle::kPoints);
  if (!altered) add("Eq. 34 (u = 1 m/s)", eq34, vis::SeriesStyle::kLine);
  chart.y_range = std::array<double, 2>{0.0, 1.2};
  return vis::render_line_chart_image(chart);
}

}  // namespace rwmi::regression
