// The random-walk cases of `rwmi study pareto` (issue 15): the paper's §3.1 point source with
// no flow (Eq. 31) and with a constant flow (Eq. 34) against the analytic Gaussian, sweeping the
// solute particle count N, the step dt and the nearest-node bin width dx. Eq. 2 is exact for a
// constant velocity (the increments are Gaussian), so dt only trades the cost of the steps; the
// error (the plane-averaged concentration profiles against Eq. 31/34) is the sampling noise
// (relative L2 ~ (2 sqrt(pi) sigma / (N dx))^(1/2), larger for smaller bins) plus the difference
// between a bin's average and the point value (~ dx^2 / (24 sigma^2), larger for larger bins).
#include <cmath>
#include <sstream>

#include "pipelines/pareto/pareto_case.hpp"
#include "pipelines/pareto/pareto_setting_grid.hpp"
#include "pipelines/pareto/rwm_reference_cases.hpp"
#include "solver/common/parallel.hpp"

namespace rwmi::pareto {
namespace {

std::vector<Setting> point_source_settings(Sweep sweep) {
  switch (sweep) {
    case Sweep::kTiny: {
      std::vector<Setting> s =
          setting_grid({{"N", {"10000", "100000"}}, {"dt", {"1e-3"}}, {"dx", {"1e-3"}}});
      const std::vector<Setting> coarse =
          setting_grid({{"N", {"100000"}}, {"dt", {"1e-3"}}, {"dx", {"2e-3"}}});
      s.insert(s.end(), coarse.begin(), coarse.end());
      return s;
    }
    case Sweep::kQuick: {
      // The paper's dt = 2e-4 s only up to N = 1e5 (it costs 5x the steps for the same error).
      std::vector<Setting> s = setting_grid({{"N", {"10000", "100000", "1000000"}},
                                             {"dt", {"1e-3"}},
                                             {"dx", {"1e-3", "2e-3", "5e-3"}}});
      const std::vector<Setting> paper_dt =
          setting_grid({{"N", {"10000", "100000"}}, {"dt", {"2e-4"}}, {"dx", {"1e-3", "2e-3"}}});
      s.insert(s.end(), paper_dt.begin(), paper_dt.end());
      return s;
    }
    case Sweep::kFull:
      break;
  }
  return setting_grid({{"N", {"10000", "30000", "100000", "300000", "1000000", "3000000"}},
                       {"dt", {"1e-4", "2e-4", "1e-3"}},
                       {"dx", {"5e-4", "1e-3", "2e-3", "5e-3"}}});
}

Outcome run_point_source_setting(const Setting& s, int threads, const Vec3& u, std::uint64_t seed) {
  ScopedThreadCount scoped(threads);
  PointSourceSpec spec;
  spec.velocity = u;
  spec.particles = static_cast<std::uint64_t>(setting_number(s, "N"));
  spec.dt = setting_number(s, "dt");
  spec.bin_width = setting_number(s, "dx");
  spec.seed = seed;
  const PointSourceResult r = run_point_source(spec);
  double worst_var = 0.0, worst_noise = 0.0;
  for (const PointSourceCheckpoint& c : r.checkpoints)
    for (const AxisCheck& a : c.axes) {
      worst_var = std::max(worst_var, std::abs(a.variance_rel_error));
      worst_noise = std::max(worst_noise, a.e_plane_noise);
    }
  std::ostringstream detail;
  detail << "variance_err_max=" << worst_var << " expected_noise_max=" << worst_noise;
  const double error = r.ledger_balanced && r.particles_left == spec.particles
                           ? r.worst_plane_error()
                           : std::numeric_limits<double>::quiet_NaN();
  return outcome_of(error, detail.str());
}

Case point_source_case(const std::string& name, const std::string& title, const std::string& eq,
                       const Vec3& u, std::uint64_t seed) {
  Case c;
  c.name = name;
  c.title = title;
  c.reference = "analytic Gaussian (paper " + eq + ")";
  c.error_measure =
      "largest relative L2 difference of the plane-averaged binned concentration along x y z "
      "from " +
      eq + " at the nodes over t = 0.02 0.05 0.1 s";
  c.settings = point_source_settings;
  c.run = [u, seed](const Setting& s, int threads) {
    return run_point_source_setting(s, threads, u, seed);
  };
  return c;
}

}  // namespace

std::vector<Case> rwm_cases() {
  return {point_source_case("rwm_point_source_no_flow", "RWM point source without flow (Eq. 31)",
                            "Eq. 31", Vec3::Zero(), 20240531),
          point_source_case("rwm_point_source_constant_flow",
                            "RWM point source in constant flow (Eq. 34)", "Eq. 34",
                            Vec3(1.0, 0.0, 0.0), 20240601)};
}

}  // namespace rwmi::pareto
