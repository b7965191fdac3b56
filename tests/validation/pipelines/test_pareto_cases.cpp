// The random-walk, DEM and coupled cases of `rwmi study pareto` (issue 15) at their tiny sweep,
// run directly (not through the study's child processes): every setting stable, its error below
// a bound justified per case, and the trade-off each sweep is about.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>

#include "pipelines/pareto/pareto_case.hpp"

namespace rwmi::pareto {
namespace {

// Runs the tiny settings of case `name` at 2 threads: error by label.
std::map<std::string, double> run_tiny(const std::vector<Case>& cases, const std::string& name) {
  for (const Case& c : cases) {
    if (c.name != name) continue;
    std::map<std::string, double> errors;
    for (const Setting& s : c.settings(Sweep::kTiny)) {
      const Outcome o = c.run(s, 2);
      EXPECT_TRUE(o.stable) << name << " " << s.label << ": " << o.detail;
      EXPECT_TRUE(std::isfinite(o.error) && o.error >= 0) << name << " " << s.label;
      std::cout << name << " | " << s.label << " | error " << o.error << " | " << o.detail << '\n';
      errors[s.label] = o.error;
    }
    return errors;
  }
  ADD_FAILURE() << "no case " << name;
  return {};
}

void expect_well_formed(const std::vector<Case>& cases) {
  std::set<std::string> names;
  for (const Case& c : cases) {
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    EXPECT_EQ(c.name.find_first_of(" ,/\n"), std::string::npos) << c.name;
    for (const std::string& text : {c.title, c.reference, c.error_measure})
      EXPECT_EQ(text.find_first_of(",\n"), std::string::npos) << c.name << ": " << text;
    for (const Sweep sweep : {Sweep::kTiny, Sweep::kQuick, Sweep::kFull}) {
      std::set<std::string> labels;
      const std::vector<Setting> settings = c.settings(sweep);
      EXPECT_FALSE(settings.empty()) << c.name;
      for (const Setting& s : settings) {
        EXPECT_TRUE(labels.insert(s.label).second) << c.name << ": " << s.label;
        EXPECT_EQ(s.label.find_first_of(",\n"), std::string::npos) << s.label;
      }
      if (sweep == Sweep::kTiny) {
        EXPECT_GE(settings.size(), 2u) << c.name;
        EXPECT_LE(settings.size(), 4u) << c.name;
      }
    }
  }
}

TEST(ParetoCases, SettingsAreWellFormed) {
  expect_well_formed(rwm_cases());
  expect_well_formed(dem_cases());
  expect_well_formed(coupled_cases());
}

// The plane-averaged profiles' relative L2 error is Poisson noise of expected size
// (2 sqrt(pi) sigma / (N dx))^(1/2): 7.1 % at N = 1e4 and 2.2 % at 1e5 (dx = 1 mm, worst
// checkpoint t = 0.1 s), plus < 0.2 % from the bin average. Over k >= 20 effective bins its
// relative spread is ~ 1/sqrt(2k) < 16 %, so twice the expectation bounds it, and the ratio of
// the two N (sqrt(10) = 3.16 expected) lies within [2, 5].
TEST(ParetoCases, RandomWalkErrorFallsAsInverseSqrtOfN) {
  const std::vector<Case> cases = rwm_cases();
  for (const std::string name : {"rwm_point_source_no_flow", "rwm_point_source_constant_flow"}) {
    auto e = run_tiny(cases, name);
    const double coarse = e["N=10000 dt=1e-3 dx=1e-3"], fine = e["N=100000 dt=1e-3 dx=1e-3"];
    EXPECT_LT(coarse, 2 * 0.071) << name;
    EXPECT_LT(fine, 2 * 0.022) << name;
    EXPECT_LT(e["N=100000 dt=1e-3 dx=2e-3"], 2 * 0.022) << name;  // less noise, floor 0.4 %
    EXPECT_GT(coarse / fine, 2.0) << name;
    EXPECT_LT(coarse / fine, 5.0) << name;
  }
}

// Velocity Verlet with the dashpot's velocity half a step behind: the errors of e and of the
// largest overlap are first order in omega dt (worst at e = 0.2, the strongest damping). They
// must fall with the step; at 0.01 of the critical step (~ t_c / 300) within 2 % (the
// contact-law test's 1 % holds at t_c / 400 for the onset phase it uses).
TEST(ParetoCases, DemErrorFallsWithTheTimeStepFraction) {
  const std::vector<Case> cases = dem_cases();
  for (const std::string name : {"dem_restitution_sphere", "dem_overlap_sphere"}) {
    auto e = run_tiny(cases, name);
    EXPECT_GT(e["dt_fraction=0.2"], e["dt_fraction=0.05"]) << name;
    EXPECT_GT(e["dt_fraction=0.05"], e["dt_fraction=0.01"]) << name;
    EXPECT_LT(e["dt_fraction=0.01"], 0.02) << name;
  }
  // The metaball: the step matters, the contact solver's tolerance hardly (the head-on pair's
  // closest points are warm-started from the last step and stationary in the gap, so its error
  // is second order in the residual): 1e-1 and 1e-3 within 1 % of each other at 0.05 of the
  // critical step. (At 0.2 the first-order onset-phase error dominates and the worst of three
  // phases jumps with any perturbation of the contact point: 4.2 % and 8.8 % measured.)
  for (const std::string name : {"dem_restitution_metaball", "dem_overlap_metaball"}) {
    auto e = run_tiny(cases, name);
    for (const std::string tol : {"1e-1", "1e-3"}) {
      const std::string at = "tolerance=" + tol + " dt_fraction=";
      EXPECT_GT(e[at + "0.2"], e[at + "0.05"]) << name << " " << tol;
      EXPECT_LT(e[at + "0.05"], 0.05) << name << " " << tol;
    }
    EXPECT_NEAR(e["tolerance=1e-1 dt_fraction=0.05"], e["tolerance=1e-3 dt_fraction=0.05"], 0.01)
        << name;
  }
}

// Zick & Homsy: the drag converges with the radius (measured -7 % at a = 4, -2.8 % at a = 6
// for ibb; the sphere-array validation's bound at a = 6 is 4 %). Jeffery: the 3 % bound
// (measured < 1 % at a = 3 and 4). ten Cate E4 at d = 4.5 cells: within the settling
// validation's 8 % (measured -5.4 %); without contacts before u_max the DEM sub-steps only
// split the fluid step's constant force, so 6 sub-steps and 29 agree within 2 %.
TEST(ParetoCases, CoupledErrorsFallWithResolution) {
  const std::vector<Case> cases = coupled_cases();
  auto zh = run_tiny(cases, "coupled_zick_homsy");
  EXPECT_GT(zh["phi=0.125 a=4 rule=ibb"], zh["phi=0.125 a=6 rule=ibb"]);
  EXPECT_LT(zh["phi=0.125 a=6 rule=ibb"], 0.04);
  EXPECT_LT(zh["phi=0.125 a=4 rule=ibb"], 0.10);
  for (const auto& [label, error] : run_tiny(cases, "coupled_jeffery"))
    EXPECT_LT(error, 0.03) << label;
  auto tc = run_tiny(cases, "coupled_ten_cate");
  const double fine_dem = tc["cells=30 dt_factor=1 dem_safety=0.2"];
  const double coarse_dem = tc["cells=30 dt_factor=1 dem_safety=1"];
  EXPECT_LT(fine_dem, 0.08);
  EXPECT_LT(coarse_dem, 0.08);
  EXPECT_NEAR(fine_dem, coarse_dem, 0.02);
}

}  // namespace
}  // namespace rwmi::pareto
