#include "pipelines/pareto/ten_cate_reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "solver/scene/scene_parser.hpp"
#include "solver/shape/shape_file.hpp"

namespace rwmi::pareto {

using nlohmann::json;

namespace {

struct TenCateCase {
  double fluid_density;  // [kg/m^3]
  double viscosity;      // dynamic [Pa s]
  double u_max;          // measured maximum settling velocity [m/s]
  double dt_coarse;      // time step at 40 cells across [s]
  double end_time;       // [s]: past the maximum, before the bottom contact
};

TenCateCase ten_cate_case(const std::string& name) {
  if (name == "E2") return {965.0, 0.212, 0.05718, 2e-3, 2.0};
  if (name == "E4") return {960.0, 0.058, 0.12224, 1e-3, 1.15};
  throw std::invalid_argument("ten Cate case E2 or E4, not " + name);
}

constexpr double kDiameter = 0.015, kGap = 0.120;

// The sphere as a one-point metaball (k = R^2; the scene scales it to the equivalent radius).
std::string write_sphere_shape(const std::string& dir) {
  ShapeFile f;
  f.name = "sphere";
  f.description = "Sphere of radius R = 1 (one control point, k = R^2).";
  f.source = "analytic";
  f.shape = Metaball({Vec3::Zero()}, {1.0});
  const std::string path = dir + "/ten_cate_sphere.json";
  write_shape_file(path, f);
  return path;
}

json ten_cate_scene(const TenCateCase& c, const TenCateSpec& spec) {
  const double dx = 0.1 / spec.cells;
  const double dt = spec.dt_factor * c.dt_coarse * 40.0 / spec.cells;
  json s = json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.1, 0.1, 0.16], "boundaries": "reflecting"},
    "fluid": {"model": "lbm"},
    "particles": {
      "materials": [{"name": "nylon", "density": 1120, "normal_stiffness": 20000,
                     "restitution": 0.5, "friction": 0.3}],
      "gravity": [0, 0, -9.81],
      "bodies": [{"shape": "sphere", "material": "nylon", "position": [0.05, 0.05, 0.0]}]
    },
    "output": {"dir": "out/fluid_particle_ten_cate", "every_steps": 1000000}
  })");
  s["domain"]["dx"] = dx;
  s["fluid"]["density"] = c.fluid_density;
  s["fluid"]["viscosity"] = c.viscosity / c.fluid_density;
  s["particles"]["shapes"] = json::array({{{"name", "sphere"},
                                           {"file", write_sphere_shape(spec.work_dir)},
                                           {"equivalent_radius", 0.5 * kDiameter}}});
  s["particles"]["bodies"][0]["position"][2] = kGap + 0.5 * kDiameter;
  s["numerics"] = {{"dt", dt},
                   {"steps", static_cast<long>(std::lround(c.end_time / dt))},
                   {"bounce_back", spec.rule}};
  if (spec.dem_safety > 0) s["numerics"]["dem_safety"] = spec.dem_safety;
  return s;
}

}  // namespace

void MapCheck::check(const scene::Simulation& sim) {
  mismatches += sim.fluid_bodies()->mismatches(sim.body_kinematics());
  ++checks;
}

double ten_cate_u_max(const std::string& case_name) {
  return ten_cate_case(case_name).u_max;
}

SettlingResult run_ten_cate(const TenCateSpec& spec, std::ostream* trace_csv) {
  const TenCateCase c = ten_cate_case(spec.case_name);
  const scene::Scene scene = scene::build_scene(ten_cate_scene(c, spec), ".");
  scene::Simulation sim(scene);
  const dem::RigidBodies& body = sim.dem()->bodies();
  const long steps = scene.numerics.steps, sample = std::max(1L, steps / 200);
  SettlingResult r;
  MapCheck map;
  map.check(sim);
  for (long k = 1; k <= steps; ++k) {
    sim.advance();
    const double u = -body.velocity[0].z();
    if (u > r.u_max) r.u_max = u, r.t_max = sim.time();
    if (trace_csv && k % sample == 0)
      *trace_csv << sim.time() << ',' << body.position[0].z() << ',' << -u << '\n';
    if (k % (steps / 8) == 0) map.check(sim);
  }
  const scene::FluidBodyTotals totals = sim.fluid_body_totals();
  r.u_max_reference = c.u_max;
  r.relative_error = r.u_max / c.u_max - 1.0;
  r.mass_drift = totals.fluid_mass_end / totals.fluid_mass_start - 1.0;
  r.mismatches = map.mismatches;
  r.checks = map.checks;
  r.diameter_cells = kDiameter / scene.domain.dx;
  r.steps = steps;
  r.dem_sub_steps = static_cast<int>(scene.bodies.sub_steps);
  return r;
}

}  // namespace rwmi::pareto
