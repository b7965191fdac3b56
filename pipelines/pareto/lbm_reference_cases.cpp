// The LBM reference problems of the Pareto study; see lbm_reference_cases.hpp.
#include "pipelines/pareto/lbm_reference_cases.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "pipelines/pareto/lbm_lattice_setup.hpp"

namespace rwmi::pareto {
namespace {

using lbm::BoundaryKind;
using lbm::LbmConfig;
using lbm::LbmSolver;

// Amplitude U of the Taylor-Green mode from the mean |u|^2 (= U^2 / 4) of one z layer.
double kinetic_amplitude(const LbmSolver& s, int n) {
  double e = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) e += velocity(s, i, j, 1).squaredNorm();
  return std::sqrt(4 * e / (n * n));
}

// The Table I columns (Ghia, Ghia & Shin 1982) at the table's interior y values.
constexpr double kGhiaY[] = {0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5000,
                             0.4531, 0.2813, 0.1719, 0.1016, 0.0703, 0.0625, 0.0547};
constexpr double kGhiaU100[] = {0.84123,  0.78871,  0.73722,  0.68717,  0.23151,
                                0.00332,  -0.13641, -0.20581, -0.21090, -0.15662,
                                -0.10150, -0.06434, -0.04775, -0.04192, -0.03717};
constexpr double kGhiaU400[] = {0.75837,  0.68439,  0.61756,  0.55892,  0.29093,
                                0.16256,  0.02135,  -0.11477, -0.17119, -0.32726,
                                -0.24299, -0.14612, -0.10338, -0.09266, -0.08186};
constexpr double kGhiaU1000[] = {0.65928,  0.57492,  0.51117,  0.46604,  0.33304,
                                 0.18719,  0.05702,  -0.06080, -0.10648, -0.27805,
                                 -0.38289, -0.29730, -0.22220, -0.20196, -0.18109};

std::vector<GhiaPoint> ghia_column(const double (&u)[15]) {
  std::vector<GhiaPoint> points;
  for (int k = 0; k < 15; ++k) points.push_back({kGhiaY[k], u[k]});
  return points;
}

// u/U on the centre line x = 1/2 at height y (fraction of the side), linear between nodes.
double centreline_velocity(const LbmSolver& s, int n, double lid, double y) {
  const double gy = y * n - 0.5;  // node j sits at y = (j + 1/2) / n
  const int j = std::min(n - 2, static_cast<int>(std::floor(gy)));
  const double f = gy - j;
  auto u_at = [&](int jj) {
    return 0.5 * (velocity(s, n / 2 - 1, jj, 0).x() + velocity(s, n / 2, jj, 0).x()) / lid;
  };
  return (1 - f) * u_at(j) + f * u_at(j + 1);
}

}  // namespace

double taylor_green_decay_ratio(const TaylorGreenSetup& setup) {
  const int n = setup.n;
  LbmConfig c = lattice_config({n, n, 3}, setup.tau, setup.collision, setup.precision);
  auto s = LbmSolver::create(c);
  const double k = 2 * kPi / n, nu = c.lattice_viscosity(), a = setup.amplitude;
  set_velocity_field(*s, [&](int i, int j, int) {
    const double x = k * (i + 0.5), y = k * (j + 0.5);
    return Vec3(a * std::sin(x) * std::cos(y), -a * std::cos(x) * std::sin(y), 0);
  });
  const long t1 = std::lround(0.05 / (nu * k * k)), t2 = std::lround(0.35 / (nu * k * k));
  s->run(t1);
  const double a1 = kinetic_amplitude(*s, n);
  s->run(t2 - t1);
  const double a2 = kinetic_amplitude(*s, n);
  return std::log(a1 / a2) / (t2 - t1) / (2 * nu * k * k);
}

PoiseuilleProfile poiseuille_profile(const PoiseuilleSetup& setup) {
  const int h = setup.width;
  LbmConfig c = lattice_config({1, h, 1}, setup.tau, setup.collision, setup.precision);
  c.trt_magic = setup.trt_magic;
  c.faces[2].kind = c.faces[3].kind = BoundaryKind::kNoSlip;
  const double g = setup.acceleration, nu = c.lattice_viscosity();
  c.body_acceleration = Vec3(g, 0, 0);
  auto s = LbmSolver::create(c);
  // The slowest mode decays as exp(-nu pi^2 t / H^2): run until it is below e^-40 ~ 4e-18.
  s->run(std::lround(40.0 * h * h / (kPi * kPi * nu)));
  PoiseuilleProfile p;
  p.u_max = g * h * h / (8 * nu);
  for (int j = 0; j < h; ++j) {
    const double y = j + 0.5;  // walls at y = 0 and y = H (domain faces)
    p.exact.push_back(g / (2 * nu) * y * (h - y));
    p.measured.push_back(velocity(*s, 0, j, 0).x());
  }
  return p;
}

double poiseuille_slip_ratio(double lambda, int width) {
  return (16 * lambda - 3) / (3.0 * width * width);
}

double profile_deviation(const PoiseuilleProfile& p, double slip_ratio) {
  double worst = 0;
  for (std::size_t j = 0; j < p.measured.size(); ++j)
    worst = std::max(worst, std::abs(p.measured[j] - p.exact[j] - slip_ratio * p.u_max) / p.u_max);
  return worst;
}

const std::vector<GhiaPoint>& ghia_centreline(int reynolds) {
  static const std::vector<GhiaPoint> re100 = ghia_column(kGhiaU100),
                                      re400 = ghia_column(kGhiaU400),
                                      re1000 = ghia_column(kGhiaU1000);
  if (reynolds == 100) return re100;
  if (reynolds == 400) return re400;
  if (reynolds == 1000) return re1000;
  throw std::invalid_argument("Ghia et al. tabulate Re = 100, 400, 1000, not " +
                              std::to_string(reynolds));
}

double cavity_ghia_deviation(const CavitySetup& setup) {
  const std::vector<GhiaPoint>& table = ghia_centreline(setup.reynolds);
  const int n = setup.n;
  const double lid = setup.lid;
  LbmConfig c = lattice_config({n, n, 1}, 0.5 + 3 * lid * n / setup.reynolds, setup.collision,
                               setup.precision);
  c.faces[0].kind = c.faces[1].kind = c.faces[2].kind = BoundaryKind::kNoSlip;
  c.faces[3].kind = BoundaryKind::kMovingWall;
  c.faces[3].velocity = Vec3(lid, 0, 0);
  auto s = LbmSolver::create(c);
  s->run(std::lround(setup.transits * n / lid));
  double worst = 0;
  for (const GhiaPoint& p : table)
    worst = std::max(worst, std::abs(centreline_velocity(*s, n, lid, p.y) - p.u));
  return worst;
}

}  // namespace rwmi::pareto
