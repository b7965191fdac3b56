#include "pipelines/stress/stress_guard.hpp"

#include <algorithm>
#include <cmath>

#include "pipelines/stress/stress_output.hpp"

namespace rwmi::stress {
namespace {

struct MeasuredError {
  double ratio, damped, elastic;
};
// `rwmi study stress` (full sweep): worst over k_n = 1e3, 1e4, 1e5, 1e6 N/m (e = 0.5 for the
// damped column). Where `rwmi study pareto`'s dem_restitution_sphere (worst over e = 0.2, 0.5,
// 0.8 and three contact-onset phases) measured more -- 4.9 % at 0.1, 6.6 % at 0.2 -- the damped
// column takes that, and 0.15 (not in the pareto sweep) the value at 0.2.
constexpr MeasuredError kMeasured[] = {
    {0.01, 0.0031, 0.00001}, {0.02, 0.0087, 0.00003}, {0.03, 0.0081, 0.00005},
    {0.05, 0.018, 0.0005},   {0.1, 0.049, 0.0027},    {0.15, 0.066, 0.0063},
    {0.2, 0.066, 0.0103},    {0.3, 0.12, 0.020},      {0.4, 0.14, 0.039},
    {0.5, 0.20, 0.048},      {0.6, 0.20, 0.069},      {0.7, 0.28, 0.055},
    {0.85, 0.38, 0.23},      {1.0, 0.28, 0.26}};

void dem_warning(const scene::BodiesConfig& b, std::vector<std::string>& out) {
  if (!b.enabled || !(b.critical_dt > 0.0) || !std::isfinite(b.critical_dt)) return;
  bool damped = false;
  for (const dem::Material& m : b.materials) damped = damped || m.restitution < 1.0;
  const double ratio = b.dem_dt / b.critical_dt;
  const double error = dem_error_at(ratio, damped);
  if (error <= 0.01) return;
  // Above 5 % (the default dem_safety's bound) a warning; between 1 and 5 % a note with the
  // step that gives 1 %.
  const double accurate = damped ? kDemAccurateRatio : 0.15;
  out.push_back(std::string(error > kDemWarnError ? "warning" : "note") +
                ": numerics.dem_dt = " + number(b.dem_dt) + " s is " + number(ratio, 3) +
                " x the critical step " + number(b.critical_dt) + " s: binary collisions at " +
                "that step missed the " + (damped ? "restitution" : "energy") + " by up to " +
                number(100.0 * error, 2) + " % (docs/stress.md); for 1 % set numerics.dem_dt <= " +
                number(accurate * b.critical_dt) +
                " s (or numerics.dem_safety <= " + number(accurate) + ")");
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

double dem_error_at(double ratio, bool damped) {
  for (const MeasuredError& m : kMeasured)
    if (ratio <= m.ratio * (1 + 1e-9)) return damped ? m.damped : m.elastic;
  return 1.0;
}

std::vector<std::string> stress_warnings(const scene::Scene& scene) {
  std::vector<std::string> out;
  dem_warning(scene.bodies, out);
  walk_warning(scene, out);
  return out;
}

}  // namespace rwmi::stress
