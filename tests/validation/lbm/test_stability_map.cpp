// Full tier: stability map. For each operator and tau in [0.5001, 2], the largest lattice
// velocity U for which a 3D Taylor-Green vortex u = U (sin x cos y cos z, -cos x sin y cos z, 0)
// on an N^3 periodic box runs T steps without the guard firing and without its kinetic energy
// growing. Bisection in log U. Writes lbm_stability_map.csv (operator, tau, u_max_stable).
// N and T default to 64 and 1000; RWMI_LBM_STABILITY_N / _STEPS override them.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "solver/common/error.hpp"
#include "tests/validation/lbm/lbm_validation.hpp"

namespace rwmi::lbm::validation {
namespace {

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : fallback;
}

double energy(const LbmSolver& s) {
  double e = 0;
  for (index_t n = 0; n < s.node_count(); n += 7) {
    double r;
    Vec3 u;
    s.moments(n, r, u);
    e += u.squaredNorm();
  }
  return e;
}

bool stable(Collision op, double tau, double u0, int n, int steps) {
  LbmConfig c = lattice_config({n, n, n}, tau, op, Precision::kFloat);
  c.mach_limit = 1.0;  // guard catches blow-ups (|u| > 0.58) and NaN
  c.expected_velocity = 0;
  auto s = LbmSolver::create(c);
  const double k = 2 * kPi / n;
  set_velocity_field(*s, [&](int i, int j, int z) {
    const double x = k * (i + 0.5), y = k * (j + 0.5), w = k * (z + 0.5);
    return Vec3(u0 * std::sin(x) * std::cos(y) * std::cos(w),
                -u0 * std::cos(x) * std::sin(y) * std::cos(w), 0);
  });
  const double e0 = energy(*s);
  try {
    for (int t = 0; t < steps; t += 100) {
      s->run(100);
      const double e = energy(*s);
      if (!(e <= 1.01 * e0)) return false;
    }
  } catch (const NumericalError&) {
    return false;
  }
  return true;
}

TEST(StabilityMap, LargestStableVelocityPerOperator) {
  const int n = env_int("RWMI_LBM_STABILITY_N", 64),
            steps = env_int("RWMI_LBM_STABILITY_STEPS", 1000);
  std::FILE* csv = std::fopen("lbm_stability_map.csv", "w");
  ASSERT_NE(csv, nullptr);
  std::fprintf(csv, "operator,tau,u_max_stable,grid,steps\n");
  const double taus[] = {0.5001, 0.5005, 0.501, 0.505, 0.51, 0.55, 0.6, 0.8, 1.0, 1.5, 2.0};
  for (Collision op : {Collision::kBgk, Collision::kTrt, Collision::kRegularized}) {
    double previous = 0;
    for (double tau : taus) {
      double lo = 1e-3, hi = 0.5;  // lattice velocities
      if (!stable(op, tau, lo, n, steps)) {
        hi = lo;
        lo = 0;
      } else if (stable(op, tau, hi, n, steps)) {
        lo = hi;
      } else {
        for (int it = 0; it < 7; ++it) {  // log bisection: ~ +-5% on U
          const double mid = std::sqrt(lo * hi);
          (stable(op, tau, mid, n, steps) ? lo : hi) = mid;
        }
      }
      std::fprintf(csv, "%s,%.4f,%.4g,%d,%d\n", to_string(op).c_str(), tau, lo, n, steps);
      std::fflush(csv);
      std::printf("%s tau=%.4f: stable up to U = %.4g\n", to_string(op).c_str(), tau, lo);
      // Physics check: more viscosity never makes an operator less stable (to bisection
      // resolution), and every operator is stable at small U once tau >= 0.51.
      if (tau >= 0.51) {
        EXPECT_GT(lo, 1e-3) << to_string(op) << " tau " << tau;
      }
      if (tau <= 1.0) {
        EXPECT_GE(lo, 0.85 * previous) << to_string(op) << " tau " << tau;
      }
      previous = lo;
    }
  }
  std::fclose(csv);
}

}  // namespace
}  // namespace rwmi::lbm::validation
