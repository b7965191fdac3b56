#pragma once
// A fixed sphere in a periodic simple cubic array (one sphere in a periodic box of side L), the
// fluid driven by a body acceleration g on the fluid nodes, against the drag coefficient K(Phi)
// of Zick & Homsy (1982, J. Fluid Mech. 115), F = 6 pi mu a U K (coupling-references.md).
// Shared by the fluid-particle validation (tests/validation/coupling/validate_sphere_array.cpp)
// and the pareto study's coupled cases (pareto_cases_coupled.cpp). Lattice units.
#include <cstdint>

#include "solver/coupling/fluid_particle.hpp"

namespace rwmi::pareto {

// Zick & Homsy's K at a tabulated Phi (0.001, 0.027, 0.064, 0.125, 0.216, 0.343); throws
// std::invalid_argument for any other Phi.
double zick_homsy_drag(double solid_fraction);
// Hasimoto (1959) / Sangani & Acrivos (1982) dilute series for K (1 / the series for 1/K).
double dilute_series_drag(double solid_fraction);

struct SphereArraySpec {
  double solid_fraction = 0.125;  // Phi (a tabulated one)
  double radius = 6.0;            // target a [dx]; the box is the integer L nearest a / shape
  coupling::BounceBack rule = coupling::BounceBack::kVelocityInterpolated;
  double tau = 1.0;  // TRT, magic Lambda = 3/16: the halfway wall at q = 1/2
};

struct SphereArrayResult {
  int box = 0;          // L [dx]
  double radius = 0.0;  // a = (a / L) L, Phi exact
  double k = 0.0, k_reference = 0.0;
  long steps = 0;
  double balance = 0.0;          // |F_links / (g N_fluid) - 1|: the steady momentum balance
  std::uint64_t mismatches = 0;  // solid map vs f >= 1 at node centres after the one update
  double relative_error() const { return k / k_reference - 1.0; }
};

// Runs to the steady state: F is the whole force per sphere, -<grad p> L^3 (the link force plus
// the pressure-gradient share g (4/3) pi a^3 of the sphere's volume); U the superficial velocity
// (all nodes, solid ones at 0), ~1e-4 by the choice of g (Re < 0.02); steady when its geometric
// tail is below 1e-5 relative. Throws NumericalError (lattice guard) or std::runtime_error (not
// steady within 400 e-folds of the slowest mode).
SphereArrayResult run_sphere_array(const SphereArraySpec& spec);

}  // namespace rwmi::pareto
