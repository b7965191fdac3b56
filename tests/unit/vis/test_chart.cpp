// Charts, used for the random-walk validation profiles of the paper's Figs. 5-6: walkers from
// a point source binned on the cell-centred grid (Eq. 16 / Eq. 32) against Eq. 31 (no flow)
// and Eq. 34 (constant flow u = (1, 0, 0) m/s), along the three axes through the source.
#include <gtest/gtest.h>
#include <vtkImageData.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "solver/common/rng.hpp"
#include "vis/chart.hpp"
#include "vis/offscreen.hpp"

namespace fs = std::filesystem;
using namespace rwmi;

namespace {

// Paper Sec. 3.1: D = 1e-3 m^2/s, dx = 1e-3 m, source at the centre of a 0.1 m box.
constexpr double kD = 1e-3, kDx = 1e-3, kT = 0.02, kBox = 0.1;
constexpr int kN = 100, kWalkers = 1000000;

struct Profiles {
  std::vector<double> x;                     // node coordinate relative to the source
  std::array<std::vector<double>, 3> c;      // sampled C along x, y, z through the source
  std::array<std::vector<double>, 3> exact;  // Eq. 31 / 34 at the nodes
};

// Exact solution of the walk (Eq. 2 with uniform u) at time t: x0 + u t + sqrt(2 D t) z.
Profiles point_source_profiles(double u) {
  const double x0 = 0.5 * kBox - 0.5 * kDx;  // on a node: node i sits at (i + 0.5) dx
  const int centre = 49;
  const int shift = int(std::lround(u * kT / kDx));
  const double mass = 1.0 / kWalkers;  // M = 1
  std::vector<double> counts(std::size_t(kN) * kN * kN, 0.0);
  const double s = std::sqrt(2 * kD * kT);
  for (int p = 0; p < kWalkers; ++p) {
    const auto z = counter_normals3(2024u, std::uint64_t(p), 0u);
    const double pos[3] = {x0 + u * kT + s * z[0], x0 + s * z[1], x0 + s * z[2]};
    int idx[3];
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      idx[a] = int(std::floor(pos[a] / kDx));
      inside = inside && idx[a] >= 0 && idx[a] < kN;
    }
    if (inside) counts[idx[0] + kN * (idx[1] + kN * idx[2])] += 1.0;
  }
  Profiles pr;
  for (int i = 0; i < kN; ++i) {
    const double r = (i - centre) * kDx;
    pr.x.push_back(r);
    for (int a = 0; a < 3; ++a) {
      int idx[3] = {centre + shift, centre, centre};  // through x0 + u t
      idx[a] += i - centre;
      const bool ok = idx[a] >= 0 && idx[a] < kN;
      // Eq. 16: C = m_s n_s / dx^3.
      pr.c[a].push_back(ok ? mass * counts[idx[0] + kN * (idx[1] + kN * idx[2])] / std::pow(kDx, 3)
                           : 0.0);
      // Eq. 31 (u = 0) / Eq. 34 (the shift u t is applied on axis x in both data and curve).
      pr.exact[a].push_back(1.0 / std::pow(4 * M_PI * kD * kT, 1.5) *
                            std::exp(-r * r / (4 * kD * kT)));
    }
  }
  return pr;
}

vis::ChartSpec profile_chart(const Profiles& pr, const std::string& title) {
  vis::ChartSpec chart;
  chart.title = title;
  chart.x_label = "distance from x0 + u t along the axis [m]";
  chart.y_label = "concentration C [1/m^3]";
  const char* axes[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    vis::Series sampled;
    sampled.name = std::string("RWM, ") + axes[a];
    sampled.x = pr.x;
    sampled.y = pr.c[a];
    sampled.style = vis::SeriesStyle::kPoints;
    sampled.marker_size = 5;
    chart.series.push_back(sampled);
  }
  vis::Series exact;
  exact.name = "analytic";
  exact.x = pr.x;
  exact.y = pr.exact[0];
  exact.color = std::array<double, 3>{0, 0, 0};
  chart.series.push_back(exact);
  chart.x_range = std::array<double, 2>{-0.025, 0.025};
  return chart;
}

// Each node within 2 sigma of the source agrees with the analytic value within 5 Poisson
// standard deviations plus 3% (point value vs. cell average: the curvature term
// dx^2 C''/24 is below 0.3% for sigma = 6.3 dx; the rest is margin).
void expect_matches(const Profiles& pr) {
  const double sigma = std::sqrt(2 * kD * kT);
  const double per_walker = 1.0 / kWalkers / std::pow(kDx, 3);
  for (int a = 0; a < 3; ++a)
    for (std::size_t i = 0; i < pr.x.size(); ++i) {
      if (std::abs(pr.x[i]) > 2 * sigma) continue;
      const double expected = pr.exact[a][i];
      const double poisson = std::sqrt(expected / per_walker) * per_walker;
      EXPECT_NEAR(pr.c[a][i], expected, 5 * poisson + 0.03 * expected)
          << "axis " << a << " node offset " << pr.x[i];
    }
}

bool has_colour(vtkImageData* image, const std::array<double, 3>& rgb) {
  int d[3];
  image->GetDimensions(d);
  const auto* px = static_cast<unsigned char*>(image->GetScalarPointer());
  int hits = 0;
  for (int i = 0; i < d[0] * d[1]; ++i) {
    int diff = 0;
    for (int c = 0; c < 3; ++c) diff += std::abs(int(px[3 * i + c]) - int(255 * rgb[c]));
    hits += diff < 40;
  }
  return hits > 20;
}

std::string output(const std::string& name) {
  return (fs::path(RWMI_TEST_OUTPUT_DIR) / name).string();
}

}  // namespace

TEST(Chart, PointSourceNoFlowMatchesEq31) {
  const Profiles pr = point_source_profiles(0.0);
  expect_matches(pr);
  const auto chart = profile_chart(pr, "Point source, no flow (Eq. 31), t = 0.02 s");
  auto image = vis::render_line_chart_image(chart);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(has_colour(image, vis::palette_color(i)));
  vis::write_png(image, output("fig5_point_source_no_flow.png"));
}

TEST(Chart, PointSourceConstantFlowMatchesEq34) {
  const Profiles pr = point_source_profiles(1.0);
  expect_matches(pr);
  vis::render_line_chart(profile_chart(pr, "Point source, u = (1, 0, 0) m/s (Eq. 34), t = 0.02 s"),
                         output("fig6_point_source_constant_flow.png"));
  EXPECT_TRUE(fs::exists(output("fig6_point_source_constant_flow.png")));
}

TEST(Chart, RejectsBadSeriesAndSupportsLogAxes) {
  vis::ChartSpec spec;
  EXPECT_THROW(vis::render_line_chart_image(spec), std::invalid_argument);
  vis::Series s;
  s.name = "bad";
  s.x = {1, 2, 3};
  s.y = {1, 2};
  spec.series = {s};
  EXPECT_THROW(vis::render_line_chart_image(spec), std::invalid_argument);
  // sigma^2(t) = 2 D t on log-log axes: a straight line.
  vis::Series line;
  line.name = "2 D t";
  for (double t = 0.01; t <= 10.0; t *= 1.5) line.x.push_back(t), line.y.push_back(2 * kD * t);
  line.style = vis::SeriesStyle::kLinePoints;
  spec.series = {line};
  spec.log_x = spec.log_y = true;
  spec.width = 400;
  spec.height = 300;
  auto image = vis::render_line_chart_image(spec);
  int d[3];
  image->GetDimensions(d);
  EXPECT_EQ(d[0], 400);
  EXPECT_TRUE(has_colour(image, vis::palette_color(0)));
}
