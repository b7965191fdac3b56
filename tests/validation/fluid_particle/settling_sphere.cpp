// Validation 5 (issue 11): a sphere settling from rest in a closed box vs the PIV measurements
// of ten Cate, Nieuwstad, Derksen & Van den Akker (2002), Phys. Fluids 14, 4012: a nylon sphere
// (d = 15 mm, rho_p = 1120 kg/m^3) in a 100 x 100 x 160 mm box of silicone oil, released with a
// 120 mm gap below it (centre at 127.5 mm; the gap reading of the waLBerla benchmark
// SettlingSphereInBox, which also lists the values below). Fluid properties, terminal velocity
// u_inf (their Table 1) and u_max / u_inf (Table 2):
//   E2: rho_f = 965 kg/m^3, mu = 0.212 Pa s, Re = 4.1,  u_inf = 0.060 m/s, u_max = 0.05718 m/s
//   E4: rho_f = 960 kg/m^3, mu = 0.058 Pa s, Re = 31.9, u_inf = 0.128 m/s, u_max = 0.12224 m/s
// The time step follows the lattice (acoustic scaling, u_max ~ 0.05 dx/dt for E4), so the
// collision operator is the scene's default for the resulting tau. The scene, the table and the
// run: pipelines/pareto/ten_cate_reference.cpp (the pareto study's settling case runs the same).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "pipelines/pareto/ten_cate_reference.hpp"
#include "solver/common/error.hpp"
#include "tests/validation/fluid_particle/fluid_particle_validation.hpp"
#include "tests/validation/rwm/validation_output.hpp"

namespace rwmi::validation {

SettlingResult run_ten_cate(const std::string& case_name, int cells, const std::string& rule) {
  std::ofstream csv(output_path("fluid_particle_ten_cate_" + case_name + "_" + rule + "_n" +
                                std::to_string(cells) + ".csv"));
  csv << "time_s,z_m,velocity_z_m_s\n";
  pareto::TenCateSpec spec;
  spec.case_name = case_name;
  spec.cells = cells;
  spec.rule = rule;
  spec.work_dir = output_path(".");
  return pareto::run_ten_cate(spec, &csv);
}

namespace {

std::string result_fields(const SettlingResult& r) {
  std::ostringstream f;
  f << "d_cells=" << r.diameter_cells << " u_max=" << r.u_max << " t_max=" << r.t_max
    << " u_max_ref=" << r.u_max_reference << " rel_error=" << r.relative_error
    << " mass_drift=" << r.mass_drift << " map_mismatches=" << r.mismatches << "/" << r.checks
    << "checks";
  return f.str();
}

}  // namespace

// u_max within `tolerance` (relative) of ten Cate's measurement, the solid map exact.
void validate_ten_cate(const std::string& case_name, double tolerance) {
  const auto start = std::chrono::steady_clock::now();
  const SettlingResult r = run_ten_cate(case_name, kFluidParticleTier.settling_cells, "ibb");
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_summary("fluid_particle_ten_cate_" + case_name,
                "tier=" + kFluidParticleTier.name + " " + result_fields(r) +
                    " tolerance=" + std::to_string(tolerance) + " wall_s=" + std::to_string(wall));
  EXPECT_EQ(r.mismatches, 0u);
  EXPECT_LT(std::abs(r.relative_error), tolerance);
  EXPECT_LT(std::abs(r.mass_drift), 1e-3);
}

// The convergence check behind the tolerances: d = 6, 9, 12 dx (40, 60, 80 cells across), the
// finest within `tolerance` of the measurement, the changes shrinking with resolution.
void validate_ten_cate_convergence(const std::string& case_name, double tolerance) {
  std::ofstream csv(output_path("fluid_particle_ten_cate_" + case_name + "_convergence.csv"));
  csv << "d_cells,u_max_m_s,t_max_s,u_max_ref_m_s,rel_error,mass_drift,map_mismatches\n";
  std::ostringstream fields;
  fields << "tier=" << kFluidParticleTier.name;
  std::vector<double> u;
  for (int cells : {40, 60, 80}) {
    const SettlingResult r = run_ten_cate(case_name, cells, "ibb");
    csv << r.diameter_cells << ',' << r.u_max << ',' << r.t_max << ',' << r.u_max_reference << ','
        << r.relative_error << ',' << r.mass_drift << ',' << r.mismatches << '\n';
    fields << " d" << std::lround(r.diameter_cells) << "_u_max=" << r.u_max << " d"
           << std::lround(r.diameter_cells) << "_rel_error=" << r.relative_error;
    u.push_back(r.u_max);
    EXPECT_EQ(r.mismatches, 0u) << cells;
    EXPECT_LT(std::abs(r.mass_drift), 1e-3) << cells;
  }
  write_summary("fluid_particle_ten_cate_" + case_name + "_convergence", fields.str());
  EXPECT_LT(std::abs(u[2] - u[1]), std::abs(u[1] - u[0]));
  EXPECT_LT(std::abs(u[2] / pareto::ten_cate_u_max(case_name) - 1.0), tolerance);
}

// The three bounce-back rules on one case: each error reported, ibb (the default) the closest
// of the rules that run through. A rule whose run the lattice guard stops (halfway at the
// density ratio 1.17 of ten Cate's spheres: docs/fluid_particle.md) is reported as unstable.
void compare_bounce_back_ten_cate(const std::string& case_name, int cells) {
  std::ostringstream fields;
  fields << "tier=" << kFluidParticleTier.name << " d_cells=" << 15.0 * cells / 100.0;
  double error[3] = {0, 0, 0};
  bool stable[3] = {true, true, true};
  const char* rules[3] = {"ibb", "linear", "halfway"};
  for (int i = 0; i < 3; ++i) {
    try {
      const SettlingResult r = run_ten_cate(case_name, cells, rules[i]);
      error[i] = r.relative_error;
      fields << " " << rules[i] << "_u_max=" << r.u_max << " " << rules[i]
             << "_rel_error=" << r.relative_error;
      EXPECT_EQ(r.mismatches, 0u) << rules[i];
    } catch (const NumericalError& e) {
      stable[i] = false;
      fields << " " << rules[i] << "=unstable";
      std::cout << rules[i] << ": " << e.what() << '\n';
    }
  }
  write_summary("fluid_particle_ten_cate_" + case_name + "_bounce_back", fields.str());
  ASSERT_TRUE(stable[0]);
  for (int i = 1; i < 3; ++i) {
    if (stable[i]) {
      EXPECT_LE(std::abs(error[0]), std::abs(error[i])) << rules[i];
    }
  }
}

}  // namespace rwmi::validation
