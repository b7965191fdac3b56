#pragma once
// Helpers shared by the scene tests: the InputError of a scene that must be refused, a
// particles.shapes entry of a shipped shape file, the solute found inside the bodies.
#include <gtest/gtest.h>

#include <string>

#include "solver/common/error.hpp"
#include "solver/scene/scene_parser.hpp"
#include "solver/scene/simulation.hpp"

namespace rwmi::scene::testing {

// The InputError of building `scene`, which must fail (a test failure if it is accepted).
inline InputError error_of(const nlohmann::json& scene) {
  try {
    build_scene(scene, ".");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "scene was accepted: " << scene.dump();
  return InputError("", "", "");
}

// particles.shapes with one shape: data/particles/<file>.json of the source tree scaled to the
// volume-equivalent radius [m].
inline nlohmann::json one_shape(const std::string& name, const std::string& file, double radius) {
  return nlohmann::json::array(
      {{{"name", name},
        {"file", std::string(RWMI_SOURCE_DIR) + "/data/particles/" + file + ".json"},
        {"equivalent_radius", radius}}});
}

// Solute particles strictly inside a body (f > 1, Eq. 3) at the bodies' current poses, the
// bodies' periodic images included (each body and its images by -L, 0, +L on periodic axes).
inline std::size_t solute_inside_bodies(const Simulation& sim, const Scene& scene) {
  const coupling::BodyPoses poses = sim.body_poses();
  const SoluteParticles& p = sim.solutes();
  const DomainConfig& d = scene.domain;
  std::vector<Vec3> shifts;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k) {
        const int step[3] = {i, j, k};
        Vec3 s = Vec3::Zero();
        bool valid = true;
        for (int a = 0; a < 3; ++a) {
          valid = valid && (step[a] == 0 || d.faces[2 * a] == FaceBoundary::kPeriodic);
          s[a] = step[a] * (d.max[a] - d.min[a]);
        }
        if (valid) shifts.push_back(s);
      }
  std::size_t inside = 0;
  for (std::size_t b = 0; b < poses.pose.size(); ++b) {
    const Metaball& shape = scene.bodies.shapes[poses.shape[b]].shape;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (const Vec3& s : shifts)
        inside += shape.value(poses.pose[b].to_body(Vec3(p.x[i], p.y[i], p.z[i]) + s)) > 1.0;
  }
  return inside;
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace rwmi::scene::testing
