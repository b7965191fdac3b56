#include "pipelines/stress/stress_guard.hpp"

#include <algorithm>
#include <cmath>

#include "pipelines/stress/stress_output.hpp"

namespace rwmi::stress {
namespace {

void dem_warning(const scene::BodiesConfig& b, std::vector<std::string>& out) {
  if (!b.enabled || !(b.critical_dt > 0.0) || !std::isfinite(b.critical_dt)) return;
  const double ratio = b.dem_dt / b.critical_dt;
  if (ratio <= kDemAccurateRatio * (1 + 1e-9)) return;
  out.push_back("warning: numerics.dem_dt = " + number(b.dem_dt) + " s is " + number(ratio, 3) +
                " x the critical step " + number(b.critical_dt) + " s; above " +
                number(kDemAccurateRatio) +
                " x the measured binary-collision errors pass 1 % (restitution up to 6 % at 0.2,"
                " docs/stress.md); for 1 % set numerics.dem_dt <= " +
                number(kDemAccurateRatio * b.critical_dt) +
                " s (or numerics.dem_safety <= " + number(kDemAccurateRatio) + ")");
}

void walk_warning(const scene::Scene& scene, std::vector<std::string>& out) {
  if (!scene.solute.enabled || !scene.bodies.enabled || scene.bodies.shapes.empty()) return;
  double radius = scene.bodies.shapes.front().equivalent_radius;
  std::string name = scene.bodies.shapes.front().name;
  for (const scene::BodyShapeConfig& s : scene.bodies.shapes)
    if (s.equivalent_radius < radius) {
      radius = s.equivalent_radius;
      name = s.name;
    }
  const double step = std::sqrt(2.0 * scene.solute.diffusion * scene.numerics.solute_dt());
  if (!(step > kWalkStepLimit * radius)) return;
  const double dt_max = std::pow(kWalkStepLimit * radius, 2) / (2.0 * scene.solute.diffusion);
  out.push_back("warning: the solute step length sqrt(2 D dt) = " + number(step) + " m is " +
                number(step / radius, 3) + " x the equivalent radius of the smallest body (" +
                name + ", " + number(radius) + " m); above " + number(kWalkStepLimit) +
                " x the walk near bodies stops keeping a uniform solute uniform (docs/stress.md);"
                " lower numerics.dt" +
                (scene.numerics.solute_every > 1 ? " x numerics.solute_every" : "") +
                " to <= " + number(dt_max) + " s or solute.diffusion");
}

}  // namespace

std::vector<std::string> stress_warnings(const scene::Scene& scene) {
  std::vector<std::string> out;
  dem_warning(scene.bodies, out);
  walk_warning(scene, out);
  return out;
}

}  // namespace rwmi::stress
