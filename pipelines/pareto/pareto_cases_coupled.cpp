// The coupled (fluid-particle) cases of `rwmi study pareto` (issue 15), each against a
// published or analytic reference:
//  * Zick & Homsy (1982) drag of a fixed sphere in a periodic simple cubic array
//    (zick_homsy_reference.hpp): sphere radius in dx, bounce-back rule, solid fraction;
//  * the Jeffery (1922) period of a prolate metaball in shear (jeffery_reference.hpp): the
//    spheroid's semi-major axis in dx;
//  * the maximum settling velocity of a sphere vs ten Cate et al. (2002), case E4
//    (ten_cate_reference.hpp): cells across the box (a multiple of 5: the 160 mm height), the time
//    step (a factor on the acoustic scaling) and the DEM sub-steps (numerics.dem_safety).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "pipelines/pareto/jeffery_reference.hpp"
#include "pipelines/pareto/pareto_case.hpp"
#include "pipelines/pareto/pareto_setting_grid.hpp"
#include "pipelines/pareto/ten_cate_reference.hpp"
#include "pipelines/pareto/zick_homsy_reference.hpp"
#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"

namespace rwmi::pareto {
namespace {

std::vector<Setting> joined(std::vector<Setting> a, const std::vector<Setting>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

Outcome unstable(const std::string& why) {
  Outcome o;
  o.stable = false;
  o.detail = why;
  return o;
}

// A fresh folder for a run's shape file, removed when the run ends.
class ScratchDir {
 public:
  ScratchDir() {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("rwmi_pareto_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

// --- Zick & Homsy --------------------------------------------------------------------------

std::vector<Setting> zick_homsy_settings(Sweep sweep) {
  if (sweep == Sweep::kTiny)
    return setting_grid({{"phi", {"0.125"}}, {"a", {"4", "6"}}, {"rule", {"ibb"}}});
  if (sweep == Sweep::kQuick)
    return joined(
        setting_grid(
            {{"phi", {"0.125"}}, {"a", {"4", "6", "8"}}, {"rule", {"ibb", "linear", "halfway"}}}),
        setting_grid({{"phi", {"0.064"}}, {"a", {"4", "6"}}, {"rule", {"ibb"}}}));
  return setting_grid({{"phi", {"0.027", "0.064", "0.125", "0.216"}},
                       {"a", {"4", "6", "8", "12"}},
                       {"rule", {"ibb", "linear", "halfway"}}});
}

coupling::BounceBack rule_named(const std::string& name) {
  for (auto r : {coupling::BounceBack::kVelocityInterpolated, coupling::BounceBack::kLinear,
                 coupling::BounceBack::kHalfway})
    if (name == coupling::bounce_back_name(r)) return r;
  throw std::invalid_argument("no bounce-back rule '" + name + "'");
}

Outcome run_zick_homsy(const Setting& s, int threads) {
  ScopedThreadCount scoped(threads);
  SphereArraySpec spec;
  spec.solid_fraction = setting_number(s, "phi");
  spec.radius = setting_number(s, "a");
  spec.rule = rule_named(setting_text(s, "rule"));
  try {
    const SphereArrayResult r = run_sphere_array(spec);
    std::ostringstream detail;
    detail << "K=" << r.k << " K_ref=" << r.k_reference << " L=" << r.box << " steps=" << r.steps
           << " balance=" << r.balance;
    return outcome_of(r.relative_error(), detail.str());
  } catch (const NumericalError& e) {
    return unstable("lattice guard at step " + std::to_string(e.step()));
  } catch (const std::runtime_error& e) {
    return unstable("not steady");
  }
}

// --- Jeffery -------------------------------------------------------------------------------

std::vector<Setting> jeffery_settings(Sweep sweep) {
  if (sweep == Sweep::kTiny) return setting_grid({{"a", {"3", "4"}}});
  if (sweep == Sweep::kQuick) return setting_grid({{"a", {"3", "4", "5", "6"}}});
  return setting_grid({{"a", {"3", "4", "5", "6", "7", "8", "10"}}});
}

Outcome run_jeffery(const Setting& s, int threads) {
  ScopedThreadCount scoped(threads);
  ScratchDir dir;
  JefferySpec spec;
  spec.half_length = static_cast<int>(setting_number(s, "a"));
  spec.quarter_periods = 1;
  spec.shape_file = dir.str() + "/prolate.json";
  try {
    const JefferyResult r = run_jeffery_orbit(spec);
    if (!r.completed) return unstable("the axis did not turn a quarter");
    std::ostringstream detail;
    detail << "T=" << r.period << " T_jeffery=" << r.period_reference << " r_orbit=" << r.r_orbit
           << " Re_p=" << r.reynolds;
    return outcome_of(r.relative_error(), detail.str());
  } catch (const NumericalError& e) {
    return unstable("lattice guard at step " + std::to_string(e.step()));
  }
}

// --- ten Cate ------------------------------------------------------------------------------

// dt_factor scales the acoustic step: larger is cheaper, with a larger Mach number and tau
// further from 1/2 (at 1, tau = 0.53 for E4; smaller factors go unstable on coarse lattices).
std::vector<Setting> settling_settings(Sweep sweep) {
  if (sweep == Sweep::kTiny)
    return setting_grid({{"cells", {"30"}}, {"dt_factor", {"1"}}, {"dem_safety", {"0.2", "1"}}});
  if (sweep == Sweep::kQuick)
    return joined(
        setting_grid({{"cells", {"20", "25", "30", "40", "50"}},
                      {"dt_factor", {"1", "1.5"}},
                      {"dem_safety", {"0.2"}}}),
        setting_grid({{"cells", {"30"}}, {"dt_factor", {"1"}}, {"dem_safety", {"0.05", "1"}}}));
  return joined(
      setting_grid({{"cells", {"20", "25", "30", "40", "50", "60", "80"}},
                    {"dt_factor", {"0.75", "1", "1.5", "2"}},
                    {"dem_safety", {"0.2"}}}),
      setting_grid(
          {{"cells", {"40", "60"}}, {"dt_factor", {"1"}}, {"dem_safety", {"0.05", "0.5", "1"}}}));
}

Outcome run_settling(const Setting& s, int threads) {
  ScopedThreadCount scoped(threads);
  ScratchDir dir;
  TenCateSpec spec;
  spec.cells = static_cast<int>(setting_number(s, "cells"));
  spec.dt_factor = setting_number(s, "dt_factor");
  spec.dem_safety = setting_number(s, "dem_safety");
  spec.work_dir = dir.str();
  try {
    const SettlingResult r = run_ten_cate(spec);
    std::ostringstream detail;
    detail << "u_max=" << r.u_max << " u_ref=" << r.u_max_reference
           << " d_cells=" << r.diameter_cells << " dem_sub_steps=" << r.dem_sub_steps
           << " mass_drift=" << r.mass_drift;
    return outcome_of(r.relative_error, detail.str());
  } catch (const NumericalError& e) {
    return unstable("lattice guard at step " + std::to_string(e.step()));
  }
}

Case make_case(const std::string& name, const std::string& title, const std::string& reference,
               const std::string& measure, std::function<std::vector<Setting>(Sweep)> settings,
               std::function<Outcome(const Setting&, int)> run) {
  Case c;
  c.name = name;
  c.title = title;
  c.reference = reference;
  c.error_measure = measure;
  c.settings = std::move(settings);
  c.run = std::move(run);
  return c;
}

}  // namespace

std::vector<Case> coupled_cases() {
  return {make_case("coupled_zick_homsy", "Sphere array drag vs Zick & Homsy",
                    "Zick & Homsy 1982 table (K at Phi 0.027 0.064 0.125 0.216)",
                    "|K / K_Zick-Homsy - 1| (TRT tau = 1; steady state)", zick_homsy_settings,
                    run_zick_homsy),
          make_case("coupled_jeffery", "Jeffery orbit period",
                    "Jeffery 1922: T = 2 pi (r + 1/r) / gamma (r fitted from the orbit)",
                    "|T_measured / T_Jeffery - 1| over a quarter period", jeffery_settings,
                    run_jeffery),
          make_case("coupled_ten_cate", "Settling sphere vs ten Cate E4",
                    "ten Cate et al. 2002 (E4: u_max = 0.12224 m/s; PIV)",
                    "|u_max / u_max_ten_Cate - 1|", settling_settings, run_settling)};
}

}  // namespace rwmi::pareto
