// Lid-driven square cavity at Re = 100 against Ghia, Ghia & Shin (1982), J. Comput. Phys. 48,
// 387-411, Table I: u/U on the vertical centre line (values checked against several public
// transcriptions of the table).
#include <gtest/gtest.h>

#include "tests/validation/lbm/lbm_validation.hpp"

namespace rwmi::lbm::validation {
namespace {

struct GhiaPoint {
  double y, u;
};
constexpr GhiaPoint kGhiaRe100[] = {{0.9766, 0.84123},  {0.9688, 0.78871},  {0.9609, 0.73722},
                                    {0.9531, 0.68717},  {0.8516, 0.23151},  {0.7344, 0.00332},
                                    {0.6172, -0.13641}, {0.5000, -0.20581}, {0.4531, -0.21090},
                                    {0.2813, -0.15662}, {0.1719, -0.10150}, {0.1016, -0.06434},
                                    {0.0703, -0.04775}, {0.0625, -0.04192}, {0.0547, -0.03717}};

TEST(Cavity, Re100CentrelineMatchesGhia) {
  constexpr int n = 64;
  constexpr double lid = 0.1, re = 100;
  LbmConfig c = lattice_config({n, n, 1}, 0.5 + 3 * lid * n / re, Collision::kTrt);
  c.faces[0].kind = c.faces[1].kind = c.faces[2].kind = BoundaryKind::kNoSlip;
  c.faces[3].kind = BoundaryKind::kMovingWall;
  c.faces[3].velocity = Vec3(lid, 0, 0);
  auto s = LbmSolver::create(c);
  // 40 lid transits: steady to better than 1e-4 at Re = 100.
  s->run(std::lround(40 * n / lid));
  double worst = 0;
  for (const GhiaPoint& p : kGhiaRe100) {
    // Centre line x = 0.5 lies between node columns n/2 - 1 and n/2; y from node centres.
    const double gy = p.y * n - 0.5;
    const int j = std::min(n - 2, static_cast<int>(std::floor(gy)));
    const double f = gy - j;
    auto u_at = [&](int jj) {
      return 0.5 * (velocity(*s, n / 2 - 1, jj, 0).x() + velocity(*s, n / 2, jj, 0).x()) / lid;
    };
    const double u = (1 - f) * u_at(j) + f * u_at(j + 1);
    worst = std::max(worst, std::abs(u - p.u));
  }
  std::printf("cavity Re=100, 64^2: max |u/U - Ghia| = %.4f\n", worst);
  // Ghia's 129^2 multigrid solution itself carries ~1e-3 errors; 64^2 LBM with Mach 0.17 adds
  // O(dx^2) and O(Ma^2) errors of a few 1e-3: 0.02 U is a clear pass/fail line.
  EXPECT_LT(worst, 0.02);
}

}  // namespace
}  // namespace rwmi::lbm::validation
