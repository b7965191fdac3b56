// The DEM cases of `rwmi study pareto` (issue 15): head-on binary collisions of two equal
// bodies (dem_reference_cases.hpp) at e = 0.2, 0.5 and 0.8 against the linear spring-dashpot's
// analytic restitution and largest overlap, sweeping the time-step fraction of the critical
// step (numerics.dem_safety) and, for the metaball, the contact solver's residual tolerance.
// The error of a setting is the worst over the three restitutions and three phases of the
// contact's onset within a step (the start gap grows by 0, 1/3, 2/3 of v0 dt). Velocity Verlet lags
// the dashpot's velocity by half a step, so both errors fall with the step as (omega dt)^1-2.
#include <cmath>
#include <sstream>

#include "pipelines/pareto/dem_reference_cases.hpp"
#include "pipelines/pareto/pareto_case.hpp"
#include "pipelines/pareto/pareto_setting_grid.hpp"
#include "solver/common/parallel.hpp"

namespace rwmi::pareto {
namespace {

enum class Measure { kRestitution, kOverlap };

std::vector<Setting> sphere_settings(Sweep sweep) {
  if (sweep == Sweep::kTiny) return setting_grid({{"dt_fraction", {"0.2", "0.05", "0.01"}}});
  if (sweep == Sweep::kQuick)
    return setting_grid({{"dt_fraction", {"0.5", "0.2", "0.1", "0.05", "0.02", "0.01"}}});
  return setting_grid(
      {{"dt_fraction", {"1", "0.5", "0.2", "0.1", "0.05", "0.02", "0.01", "0.005", "0.002"}}});
}

std::vector<Setting> metaball_settings(Sweep sweep) {
  if (sweep == Sweep::kTiny)
    return setting_grid({{"tolerance", {"1e-1", "1e-3"}}, {"dt_fraction", {"0.2", "0.05"}}});
  if (sweep == Sweep::kQuick)
    return setting_grid({{"tolerance", {"1e-1", "1e-2", "1e-3", "1e-6"}},
                         {"dt_fraction", {"0.5", "0.2", "0.05", "0.01"}}});
  return setting_grid({{"tolerance", {"3e-1", "1e-1", "1e-2", "1e-3", "1e-6", "1e-10"}},
                       {"dt_fraction", {"1", "0.5", "0.2", "0.1", "0.05", "0.02", "0.01"}}});
}

// The relative error of one collision; NaN when the bodies never separated.
double collision_error(const BinaryCollisionResult& r, double e, Measure measure) {
  if (!r.separated) return NAN;
  return measure == Measure::kRestitution ? r.restitution / e - 1.0
                                          : r.max_overlap / r.max_overlap_reference - 1.0;
}

// The larger magnitude; NaN wins (a failed collision makes the setting unstable).
double worse(double a, double b) {
  return std::isnan(a) || std::isnan(b) ? NAN : std::max(std::abs(a), std::abs(b));
}

Outcome run_collisions(const Setting& s, int threads, CollisionShape shape, Measure measure) {
  ScopedThreadCount scoped(threads);
  BinaryCollisionSpec spec;
  spec.shape = shape;
  spec.dt_fraction = setting_number(s, "dt_fraction");
  if (shape == CollisionShape::kMetaball) spec.tolerance = setting_number(s, "tolerance");
  double worst = 0.0;
  std::ostringstream detail;
  for (const double e : {0.2, 0.5, 0.8}) {
    spec.restitution = e;
    double worst_e = 0.0;
    for (const double phase : {0.0, 1.0 / 3.0, 2.0 / 3.0}) {
      spec.phase = phase;
      worst_e = worse(worst_e, collision_error(run_binary_collision(spec), e, measure));
    }
    worst = worse(worst, worst_e);
    detail << (e == 0.2 ? "" : " ") << "e" << e << "_worst_error=" << worst_e;
  }
  return outcome_of(worst, detail.str());
}

Case collision_case(const std::string& name, const std::string& title, CollisionShape shape,
                    Measure measure) {
  Case c;
  c.name = name;
  c.title = title;
  if (measure == Measure::kRestitution) {
    c.reference = "analytic: the requested e of the linear spring-dashpot (exact)";
    c.error_measure = "largest |e_measured / e - 1| over e = 0.2 0.5 0.8 and 3 onset phases";
  } else {
    c.reference = "analytic: v0 sqrt(m_eff/k_n) exp(-zeta acos(zeta) / sqrt(1 - zeta^2))";
    c.error_measure =
        "largest |delta_max / delta_max_analytic - 1| over e = 0.2 0.5 0.8 and 3 onset phases";
  }
  c.settings = shape == CollisionShape::kSphere ? sphere_settings : metaball_settings;
  c.run = [shape, measure](const Setting& s, int threads) {
    return run_collisions(s, threads, shape, measure);
  };
  return c;
}

}  // namespace

std::vector<Case> dem_cases() {
  return {collision_case("dem_restitution_sphere", "DEM sphere pair restitution",
                         CollisionShape::kSphere, Measure::kRestitution),
          collision_case("dem_overlap_sphere", "DEM sphere pair largest overlap",
                         CollisionShape::kSphere, Measure::kOverlap),
          collision_case("dem_restitution_metaball", "DEM metaball pair restitution",
                         CollisionShape::kMetaball, Measure::kRestitution),
          collision_case("dem_overlap_metaball", "DEM metaball pair largest overlap",
                         CollisionShape::kMetaball, Measure::kOverlap)};
}

}  // namespace rwmi::pareto
