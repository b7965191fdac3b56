#include "solver/coupling/coupled_stability.hpp"

#include <algorithm>

namespace rwmi::coupling {
namespace {

// Produced by `rwmi study stability --parts coupled` (the full map: tau in {0.50015 (the
// default scene's tau; --taus 0.50015 --threads 1), 0.5006, 0.501,
// 0.505, 0.51, 0.55, 0.6, 0.8, 1.0}, R = 5 dx, 6R x 4R x 4R periodic box, 20 cells and >= 3000
// steps, bisection in log u over [0.005, 0.28] to 5 %; run split over processes with --taus and
// joined, docs/stability.md "Regenerating"): the max_stable_u column of its
// stability_coupled.csv. 0: unstable already at u = 0.005 (every moving body is refused).
// Columns per operator: linear, ibb, halfway.
struct CoupledStabilityRow {
  double tau;
  double bgk[3], trt[3], regularized[3];
};
constexpr CoupledStabilityRow kMap[] = {
    // clang-format off
    //  tau      bgk: linear ibb halfway   trt: linear ibb halfway   regularized
    {0.50015, {0.02335, 0, 0}, {0.01031, 0, 0}, {0.09919, 0, 0.00827}},
    {0.5006, {0.04243, 0, 0.005851}, {0.02262, 0.01411, 0.006848}, {0.09919, 0, 0.02059}},
    {0.501, {0.07018, 0, 0.009378}, {0.03405, 0.01503, 0.009987}, {0.109, 0, 0.03861}},
    {0.505, {0.154, 0, 0.04243}, {0.1402, 0.02565, 0.04663}, {0.1358, 0.1316, 0.05997}},
    {0.51, {0.159, 0, 0.07712}, {0.1447, 0.04966, 0.08475}, {0.159, 0.159, 0.0659}},
    {0.55, {0.159, 0.2044, 0.1276}, {0.159, 0.186, 0.1198}, {0.1641, 0.1981, 0.1276}},
    {0.6, {0.1693, 0.211, 0.154}, {0.1641, 0.1981, 0.1358}, {0.1693, 0.2044, 0.1447}},
    {0.8, {0.2044, 0.2319, 0.1981}, {0.1981, 0.2247, 0.1803}, {0.2044, 0.2247, 0.186}},
    {1.0, {0.2044, 0.2319, 0.2044}, {0.2044, 0.2319, 0.2044}, {0.2044, 0.2319, 0.2044}},
    // clang-format on
};
constexpr int kRows = sizeof(kMap) / sizeof(kMap[0]);

int rule_column(BounceBack rule) {
  switch (rule) {
    case BounceBack::kLinear:
      return 0;
    case BounceBack::kVelocityInterpolated:
      return 1;
    default:
      return 2;
  }
}

double entry(const CoupledStabilityRow& row, lbm::Collision collision, BounceBack rule) {
  const int k = rule_column(rule);
  switch (collision) {
    case lbm::Collision::kBgk:
      return row.bgk[k];
    case lbm::Collision::kTrt:
      return row.trt[k];
    default:
      return row.regularized[k];
  }
}

}  // namespace

double stable_body_lattice_velocity(lbm::Collision collision, BounceBack rule, double tau) {
  if (tau <= 0.5) return 0.0;
  if (tau <= kMap[0].tau)
    return entry(kMap[0], collision, rule) * (tau - 0.5) / (kMap[0].tau - 0.5);
  for (int r = 1; r < kRows; ++r)
    if (tau <= kMap[r].tau)
      return tau == kMap[r].tau
                 ? entry(kMap[r], collision, rule)
                 : std::min(entry(kMap[r - 1], collision, rule), entry(kMap[r], collision, rule));
  return entry(kMap[kRows - 1], collision, rule);
}

std::vector<double> coupled_stability_taus() {
  std::vector<double> taus;
  for (const CoupledStabilityRow& row : kMap) taus.push_back(row.tau);
  return taus;
}

}  // namespace rwmi::coupling
