#pragma once
// A sphere settling from rest in a closed box through the scene time loop (scene::Simulation)
// vs the PIV measurements of ten Cate, Nieuwstad, Derksen & Van den Akker (2002), Phys. Fluids
// 14, 4012: a nylon sphere (d = 15 mm, rho_p = 1120 kg/m^3) in a 100 x 100 x 160 mm box of
// silicone oil, released with a 120 mm gap below it (centre at 127.5 mm; the gap reading of the
// waLBerla benchmark SettlingSphereInBox, which also lists the values below). Fluid properties,
// terminal velocity u_inf (their Table 1) and u_max / u_inf (Table 2):
//   E2: rho_f = 965 kg/m^3, mu = 0.212 Pa s, Re = 4.1,  u_inf = 0.060 m/s, u_max = 0.05718 m/s
//   E4: rho_f = 960 kg/m^3, mu = 0.058 Pa s, Re = 31.9, u_inf = 0.128 m/s, u_max = 0.12224 m/s
// The time step follows the lattice (acoustic scaling, u_max ~ 0.05 dx/dt for E4 at
// dt_factor 1), so the collision operator is the scene's default for the resulting tau.
// Shared by the fluid-particle validation (tests/validation/fluid_particle/settling_sphere.cpp)
// and the pareto study's coupled cases (pareto_cases_coupled.cpp).
#include <ostream>
#include <string>

#include "solver/scene/simulation.hpp"

namespace rwmi::pareto {

// The solid map against f >= 1 at the node centres now, mismatches summed over the checks.
struct MapCheck {
  unsigned long mismatches = 0;
  int checks = 0;
  void check(const scene::Simulation& sim);
};

struct TenCateSpec {
  std::string case_name = "E4";  // "E2" or "E4"
  int cells = 40;                // lattice cells across the 100 mm width
  std::string rule = "ibb";      // numerics.bounce_back: "ibb", "linear", "halfway"
  double dt_factor = 1.0;        // dt = dt_factor x the acoustic-scaled step
  double dem_safety = 0.0;       // numerics.dem_safety (DEM sub-steps); 0: the scene default
  // Where the sphere's shape file is written (a folder that exists).
  std::string work_dir = ".";
};

struct SettlingResult {
  double u_max = 0.0;            // maximum settling velocity [m/s]
  double t_max = 0.0;            // when it was reached [s]
  double u_max_reference = 0.0;  // ten Cate's measurement
  double relative_error = 0.0;
  double mass_drift = 0.0;       // (fluid mass end - start) / start
  unsigned long mismatches = 0;  // solid map vs f >= 1 at node centres, summed over the checks
  int checks = 0;
  double diameter_cells = 0.0;
  long steps = 0;
  int dem_sub_steps = 0;
};

// ten Cate's measured u_max for "E2" or "E4" (std::invalid_argument otherwise).
double ten_cate_u_max(const std::string& case_name);

// Runs to past the maximum (before the bottom contact). trace_csv (optional) receives
// "time_s,z_m,velocity_z_m_s" rows (about 200). Throws NumericalError from the lattice guard.
SettlingResult run_ten_cate(const TenCateSpec& spec, std::ostream* trace_csv = nullptr);

}  // namespace rwmi::pareto
