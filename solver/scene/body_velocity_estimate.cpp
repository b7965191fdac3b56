#include "solver/scene/body_velocity_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

#include "solver/common/error.hpp"
#include "solver/coupling/coupled_stability.hpp"
#include "solver/lbm/lbm_config.hpp"

namespace rwmi::scene {

double schiller_naumann_drag(double reynolds) {
  if (reynolds >= 1000.0) return 0.44;
  return 24.0 / reynolds * (1.0 + 0.15 * std::pow(reynolds, 0.687));
}

double terminal_speed(double particle_density, double fluid_density, double viscosity,
                      double gravity, double diameter) {
  const double drive = std::abs(particle_density - fluid_density) * std::abs(gravity);
  if (drive == 0.0 || fluid_density <= 0.0 || diameter <= 0.0) return 0.0;
  const double volume = M_PI * diameter * diameter * diameter / 6.0;
  const double area = 0.25 * M_PI * diameter * diameter;
  // Drag minus apparent weight: increasing in U (C_d U^2 grows with U in both regimes).
  auto excess = [&](double u) {
    const double re = u * diameter / viscosity;
    return 0.5 * fluid_density * schiller_naumann_drag(re) * area * u * u - drive * volume;
  };
  const double mu = fluid_density * viscosity;
  double lo = 0.0, hi = drive * diameter * diameter / (18.0 * mu);  // Stokes: drag there >= weight
  for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) > 0.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

double oscillation_peak_speed(const dem::PrescribedAcceleration& oscillation) {
  return std::abs(oscillation.amplitude) * oscillation.period / (2.0 * M_PI);
}

const BodySpeedEstimate* BodySpeedReport::largest() const {
  const BodySpeedEstimate* best = nullptr;
  for (const BodySpeedEstimate& e : estimates)
    if (!best || e.speed > best->speed) best = &e;
  return best;
}

namespace {

std::string brief(double x, int digits = 3) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, x);
  return text;
}

// The operator and bounce-back rule with the highest coupled limit at tau, as advice naming
// numerics.collision / numerics.bounce_back, or that the scene already uses the best pair.
std::string operator_advice(lbm::Collision collision, coupling::BounceBack rule, double tau) {
  lbm::Collision best_c = collision;
  coupling::BounceBack best_r = rule;
  double best = coupling::stable_body_lattice_velocity(collision, rule, tau);
  for (lbm::Collision c :
       {lbm::Collision::kBgk, lbm::Collision::kTrt, lbm::Collision::kRegularized})
    for (coupling::BounceBack r :
         {coupling::BounceBack::kLinear, coupling::BounceBack::kVelocityInterpolated,
          coupling::BounceBack::kHalfway})
      if (coupling::stable_body_lattice_velocity(c, r, tau) > best) {
        best = coupling::stable_body_lattice_velocity(c, r, tau);
        best_c = c;
        best_r = r;
      }
  if (best_c == collision && best_r == rule)
    return " (numerics.collision = \"" + lbm::to_string(collision) +
           "\" with numerics.bounce_back = \"" + coupling::bounce_back_name(rule) +
           "\" is already the most stable pair at this tau)";
  std::string advice = ", or ";
  if (best_c != collision) advice += "numerics.collision = \"" + lbm::to_string(best_c) + "\"";
  if (best_c != collision && best_r != rule) advice += " with ";
  if (best_r != rule)
    advice += "numerics.bounce_back = \"" + std::string(coupling::bounce_back_name(best_r)) + "\"";
  return advice + " (stable to " + brief(best) + ")";
}

// The free-body estimate of one shape and material.
BodySpeedEstimate free_body_estimate(const Scene& scene, int shape, int material) {
  const BodiesConfig& p = scene.bodies;
  const double d = 2.0 * p.shapes[shape].equivalent_radius;
  const double rho_p = p.materials[material].density, rho_f = scene.fluid.density;
  const double nu = scene.fluid.lbm.viscosity, g = p.forces.gravity.norm();
  const double settling = terminal_speed(rho_p, rho_f, nu, g, d);
  const double shaking = oscillation_peak_speed(p.forces.oscillation);
  BodySpeedEstimate e;
  e.what = "shape " + p.shapes[shape].name + ", material " + p.material_names[material] + ": ";
  if (shaking > settling) {
    e.speed = shaking;
    e.what += "peak speed a P / (2 pi) of particles.oscillation";
  } else {
    e.speed = settling;
    e.what +=
        "terminal settling speed (Schiller-Naumann drag, Re " + brief(settling * d / nu) + ")";
  }
  return e;
}

}  // namespace

BodySpeedReport estimate_body_speeds(const Scene& scene) {
  BodySpeedReport report;
  if (scene.fluid.model != FlowModel::kLbm || !scene.bodies.enabled) return report;
  const lbm::LbmConfig& c = scene.fluid.lbm;
  report.tau = c.tau();
  report.stable_limit =
      coupling::stable_body_lattice_velocity(c.collision, scene.bodies.bounce_back, report.tau);
  std::map<std::pair<int, int>, bool> seen;
  for (std::size_t i = 0; i < scene.bodies.initial.size(); ++i) {
    const BodyConfig& b = scene.bodies.initial[i];
    if (b.fixed) continue;
    if (b.driven) {
      BodySpeedEstimate e;
      const double r = scene.bodies.shapes[b.shape].contact.bounding_radius;
      e.speed = b.velocity.norm() + b.angular_velocity.norm() * r;
      e.what = "particles.bodies[" + std::to_string(i) + "] (driven): |v| + |omega| R_bound";
      report.estimates.push_back(e);
    } else if (!seen[{b.shape, b.material}]) {
      seen[{b.shape, b.material}] = true;
      report.estimates.push_back(free_body_estimate(scene, b.shape, b.material));
    }
  }
  for (BodySpeedEstimate& e : report.estimates) e.lattice = c.units.velocity_to_lattice(e.speed);
  return report;
}

std::vector<std::string> check_body_speeds(const Scene& scene) {
  const BodySpeedReport r = estimate_body_speeds(scene);
  std::vector<std::string> lines;
  const BodySpeedEstimate* top = r.largest();
  if (!top) return lines;
  const lbm::Collision collision = scene.fluid.lbm.collision;
  const coupling::BounceBack rule = scene.bodies.bounce_back;
  const std::string limit =
      "lattice velocity " + brief(r.stable_limit) + " of " + lbm::to_string(collision) + " with " +
      coupling::bounce_back_name(rule) + " bounce-back at tau = " + brief(r.tau, 6) +
      " (coupled stability map, docs/stability.md)";
  const std::string remedy = "a smaller numerics.dt (u scales with dt/dx) or a larger domain.dx" +
                             operator_advice(collision, rule, r.tau);
  if (top->lattice > r.stable_limit)
    throw InputError("numerics.dt", format_number(scene.numerics.dt),
                     "a step for which the bodies' peak lattice velocity U dt/dx stays below the "
                     "stable " +
                         limit + "; estimated U = " + brief(top->speed) + " m/s = " +
                         brief(top->lattice) + " dx/dt (" + top->what + "); remedy: " + remedy);
  for (const BodySpeedEstimate& e : r.estimates)
    lines.push_back("body speed: " + e.what + ": " + brief(e.speed) + " m/s = " + brief(e.lattice) +
                    " dx/dt (stable " + limit + ")");
  if (top->lattice > kBodySpeedWarning * r.stable_limit)
    lines.push_back("warning: the bodies' estimated peak lattice velocity " + brief(top->lattice) +
                    " is above " + brief(100 * kBodySpeedWarning) + "% of the stable " + limit +
                    "; consider " + remedy);
  return lines;
}

}  // namespace rwmi::scene
