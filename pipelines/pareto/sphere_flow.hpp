#pragma once
// The sphere of the fluid-particle validations of issue 11 (fluid_particle_validation.hpp) and
// of the pareto study's Zick & Homsy case (zick_homsy_reference.hpp):
// coupling::CoupledSphere (solver/coupling/coupled_sphere.hpp), and a run to a steady state.
#include <functional>

#include "solver/coupling/coupled_sphere.hpp"

namespace rwmi::pareto {

using coupling::CoupledSphere;
using coupling::SphereMotion;

// Runs until the monitored quantity is steady: every `interval` steps the change d of
// `monitor` is taken, and with the ratio r of successive changes (a geometric tail: the slowest
// decaying mode dominates late) the change still to come, d r / (1 - r), must fall below
// rel_tol |value| twice in a row. Returns the steps taken; throws NumericalError after
// max_steps.
long run_until_steady(CoupledSphere& s, const std::function<double(CoupledSphere&)>& monitor,
                      long interval, double rel_tol, long max_steps);

}  // namespace rwmi::pareto
