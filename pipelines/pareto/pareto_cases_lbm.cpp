// The LBM cases of `rwmi study pareto` (issue 15): Taylor-Green decay, body-force Poiseuille
// and the lid-driven cavity, each against an independent reference (lbm_reference_cases.hpp),
// swept over the settings that trade run time for error: resolution, float/double storage,
// collision operator and tau (or the Reynolds number for the cavity).
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>

#include "pipelines/pareto/lbm_reference_cases.hpp"
#include "pipelines/pareto/pareto_case.hpp"
#include "pipelines/pareto/pareto_setting_grid.hpp"
#include "solver/common/error.hpp"

namespace rwmi::pareto {
namespace {

using lbm::Collision;
using lbm::Precision;

Collision collision(const Setting& s) {
  return lbm::parse_collision("collision", setting_text(s, "collision"));
}
Precision precision(const Setting& s) {
  return lbm::parse_precision("precision", setting_text(s, "precision"));
}

const std::vector<std::string> kPrecisions = {"double", "float"};
const std::vector<std::string> kOperators = {"bgk", "trt", "regularized"};

// --- Taylor-Green ------------------------------------------------------------------------------

std::vector<Setting> taylor_green_settings(Sweep sweep) {
  switch (sweep) {
    case Sweep::kTiny:
      return concat(setting_grid({{"n", {"8", "16", "32"}},
                                  {"precision", {"double"}, true},
                                  {"collision", {"bgk"}, true},
                                  {"tau", {"1"}}}),
                    setting_grid({{"n", {"8"}},
                                  {"precision", {"float"}, true},
                                  {"collision", {"bgk"}, true},
                                  {"tau", {"1"}}}));
    case Sweep::kQuick:
      return setting_grid({{"n", {"8", "16", "32", "64"}},
                           {"precision", kPrecisions, true},
                           {"collision", kOperators, true},
                           {"tau", {"0.6", "0.8", "1"}}});
    default:
      return setting_grid({{"n", {"8", "16", "32", "64", "128"}},
                           {"precision", kPrecisions, true},
                           {"collision", kOperators, true},
                           {"tau", {"0.51", "0.6", "0.8", "1", "1.5"}}});
  }
}

Outcome run_taylor_green(const Setting& s, int) {
  TaylorGreenSetup setup;
  setup.n = static_cast<int>(setting_number(s, "n"));
  setup.tau = setting_number(s, "tau");
  setup.collision = collision(s);
  setup.precision = precision(s);
  const double ratio = taylor_green_decay_ratio(setup);
  Outcome o;
  o.stable = std::isfinite(ratio);
  o.error = std::abs(ratio - 1);
  o.detail = "rate/(2 nu k^2)=" + format_printf("%.6f", ratio);
  return o;
}

// --- Poiseuille --------------------------------------------------------------------------------

constexpr double kPoiseuilleCentreVelocity = 0.01;  // u_max, lattice units (Mach 0.017)

std::vector<Setting> poiseuille_settings(Sweep sweep) {
  switch (sweep) {
    case Sweep::kTiny:
      return concat(setting_grid({{"H", {"4", "8", "16"}},
                                  {"precision", {"double"}, true},
                                  {"collision", {"bgk"}, true},
                                  {"tau", {"0.8"}}}),
                    setting_grid({{"H", {"8"}},
                                  {"precision", {"float"}, true},
                                  {"collision", {"bgk"}, true},
                                  {"tau", {"0.8"}}}));
    case Sweep::kQuick:
      return setting_grid({{"H", {"4", "8", "16", "32"}},
                           {"precision", kPrecisions, true},
                           {"collision", kOperators, true},
                           {"tau", {"0.6", "0.8", "1", "2"}}});
    default:
      return setting_grid({{"H", {"4", "8", "16", "32", "64"}},
                           {"precision", kPrecisions, true},
                           {"collision", kOperators, true},
                           {"tau", {"0.51", "0.6", "0.8", "1", "2"}}});
  }
}

Outcome run_poiseuille(const Setting& s, int) {
  PoiseuilleSetup setup;
  setup.width = static_cast<int>(setting_number(s, "H"));
  setup.tau = setting_number(s, "tau");
  setup.collision = collision(s);
  setup.precision = precision(s);
  const double nu = (setup.tau - 0.5) / 3;
  setup.acceleration = 8 * nu * kPoiseuilleCentreVelocity / (setup.width * setup.width);
  const PoiseuilleProfile p = poiseuille_profile(setup);
  Outcome o;
  o.error = profile_deviation(p, 0.0);  // against the exact parabola: the slip is an error
  o.stable = std::isfinite(o.error);
  const double centre = p.measured[p.measured.size() / 2];
  o.detail = "u(H/2)/u_max=" + format_printf("%.6f", centre / p.u_max);
  return o;
}

// --- lid-driven cavity -------------------------------------------------------------------------

std::vector<Setting> cavity_settings(Sweep sweep) {
  switch (sweep) {
    case Sweep::kTiny:
      return setting_grid({{"Re", {"100"}},
                           {"n", {"32", "48"}},
                           {"precision", {"double"}, true},
                           {"collision", {"trt"}, true}});
    case Sweep::kQuick:
      return concat(setting_grid({{"Re", {"100"}},
                                  {"n", {"32", "64"}},
                                  {"precision", kPrecisions, true},
                                  {"collision", kOperators, true}}),
                    setting_grid({{"Re", {"100"}},
                                  {"n", {"128"}},
                                  {"precision", kPrecisions, true},
                                  {"collision", {"trt"}, true}}));
    default:
      return setting_grid({{"Re", {"100", "400", "1000"}},
                           {"n", {"32", "64", "128", "256"}},
                           {"precision", kPrecisions, true},
                           {"collision", kOperators, true}});
  }
}

Outcome run_cavity(const Setting& s, int) {
  CavitySetup setup;
  setup.reynolds = static_cast<int>(setting_number(s, "Re"));
  setup.n = static_cast<int>(setting_number(s, "n"));
  setup.collision = collision(s);
  setup.precision = precision(s);
  setup.lid = 0.1;  // Mach 0.17
  // Lid transits to the steady state: 40 at Re = 100 (steady to 1e-4); the slower
  // recirculation at higher Re needs more.
  setup.transits = setup.reynolds <= 100 ? 40 : setup.reynolds <= 400 ? 60 : 100;
  Outcome o;
  o.error = cavity_ghia_deviation(setup);
  o.stable = std::isfinite(o.error);
  o.detail = "tau=" + format_printf("%.4f", 0.5 + 3 * setup.lid * setup.n / setup.reynolds);
  return o;
}

}  // namespace

std::vector<Case> lbm_cases() {
  std::vector<Case> cases;
  cases.push_back({"lbm_taylor_green", "LBM Taylor-Green vortex decay rate",
                   "analytic decay exp(-2 nu k^2 t)",
                   "|measured decay rate / (2 nu k^2) - 1| (U = 0.02)", taylor_green_settings,
                   run_taylor_green});
  cases.push_back({"lbm_poiseuille", "LBM body-force Poiseuille channel",
                   "analytic parabola g y (H - y) / (2 nu) (no slip at the walls)",
                   "max |u - u_exact| / u_max across the channel (u_max = 0.01)",
                   poiseuille_settings, run_poiseuille});
  cases.push_back({"lbm_cavity", "LBM lid-driven cavity vs Ghia et al.",
                   "Ghia Ghia & Shin (1982) Table I (vertical centre line)",
                   "max |u/U - u_Ghia/U| over the 15 interior table points (U = 0.1)",
                   cavity_settings, run_cavity});
  return cases;
}

}  // namespace rwmi::pareto
