#pragma once
// A small scene with every coupling on, shared by the checkpoint and crash-safety tests: two
// free bodies (a sphere and shape A, R_eq = 3 mm) settling onto each other through a
// lattice-Boltzmann fluid that holds a solute cloud -- fluid-particle links with their q warm
// starts and refills, the solute-body interaction, DEM contacts. 60 steps of 0.5 ms; each test
// adds its own `output` keys.
#include <nlohmann/json.hpp>
#include <string>

namespace rwmi_testing {

inline nlohmann::json settling_pair_scene(const std::string& particles_dir) {
  nlohmann::json s = nlohmann::json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.016, 0.016, 0.02], "dx": 1e-3,
               "boundaries": "reflecting"},
    "fluid": {"model": "lbm", "density": 960, "viscosity": 6.0417e-5,
              "boundaries": {"x_min": "no_slip", "x_max": "no_slip", "y_min": "no_slip",
                             "y_max": "no_slip", "z_min": "no_slip", "z_max": "no_slip"}},
    "particles": {
      "materials": [{"name": "nylon", "density": 3000, "normal_stiffness": 20000,
                     "restitution": 0.5, "friction": 0.3}],
      "gravity": [0, 0, -9.81],
      "bodies": [{"shape": "ball", "position": [0.008, 0.008, 0.004]},
                 {"shape": "A", "position": [0.0085, 0.0075, 0.0115]}]
    },
    "solute": {"diffusion": 1e-7, "total_mass": 1e-6, "seed": 3,
               "sources": [{"type": "box", "min": [0.001, 0.001, 0.001],
                            "max": [0.015, 0.015, 0.019], "count": 4000}]},
    "output": {"every_steps": 10, "fields": ["concentration", "velocity", "density", "solid"]},
    "numerics": {"dt": 0.0005, "steps": 60}
  })");
  s["particles"]["shapes"] = nlohmann::json::array(
      {{{"name", "ball"}, {"file", particles_dir + "/sphere.json"}, {"equivalent_radius", 0.003}},
       {{"name", "A"}, {"file", particles_dir + "/A.json"}, {"equivalent_radius", 0.003}}});
  return s;
}

}  // namespace rwmi_testing
