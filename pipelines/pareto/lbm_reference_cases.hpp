#pragma once
// The LBM reference problems of the Pareto study (issue 15), each against a reference nobody
// here wrote. The validation tests (tests/validation/lbm) and the study's cases
// (pareto_cases_lbm.cpp) run them through these functions, so each set-up exists once.
// Lattice units throughout (dx = dt = rho0 = 1).
#include <vector>

#include "solver/lbm/lbm_config.hpp"

namespace rwmi::pareto {

// 2D Taylor-Green vortex u = U (sin kx cos ky, -cos kx sin ky, 0) on an n x n x 3 periodic
// box, k = 2 pi / n; it decays as exp(-2 nu k^2 t) (kinetic amplitude).
struct TaylorGreenSetup {
  int n = 32;
  double tau = 0.7;
  lbm::Collision collision = lbm::Collision::kBgk;
  lbm::Precision precision = lbm::Precision::kDouble;
  double amplitude = 0.02;  // U, lattice units
};

// Measured decay rate / (2 nu k^2): fitted between nu k^2 t = 0.05 (after the equilibrium-start
// transient) and 0.35. Throws NumericalError when the run blows up.
double taylor_green_decay_ratio(const TaylorGreenSetup& setup);

// Body-force Poiseuille flow between halfway bounce-back walls at y = 0 and y = H (domain
// faces), periodic in x and z, run to steady state (the slowest mode below e^-40).
struct PoiseuilleSetup {
  int width = 8;  // H, nodes across the channel
  double tau = 0.8;
  lbm::Collision collision = lbm::Collision::kBgk;
  lbm::Precision precision = lbm::Precision::kDouble;
  double trt_magic = 3.0 / 16.0;
  double acceleration = 1e-6;  // g, lattice units
};

struct PoiseuilleProfile {
  std::vector<double> measured, exact;  // u_x at y = j + 1/2; exact = g y (H - y) / (2 nu)
  double u_max = 0.0;                   // g H^2 / (8 nu)
};

PoiseuilleProfile poiseuille_profile(const PoiseuilleSetup& setup);

// Ginzburg & d'Humieres (2003): the steady LBM profile is the parabola plus a uniform slip
// u_s / u_max = (16 Lambda - 3) / (3 H^2), Lambda = (tau+ - 1/2)(tau- - 1/2).
double poiseuille_slip_ratio(double lambda, int width);

// Largest |u - exact - slip_ratio u_max| / u_max over the channel.
double profile_deviation(const PoiseuilleProfile& profile, double slip_ratio);

// Ghia, Ghia & Shin (1982), J. Comput. Phys. 48, 387-411, Table I: u/U on the vertical centre
// line of the lid-driven square cavity (the interior points; the walls give 0 and 1).
struct GhiaPoint {
  double y, u;
};
// Re = 100, 400 or 1000; anything else throws std::invalid_argument.
const std::vector<GhiaPoint>& ghia_centreline(int reynolds);

// Lid-driven square cavity on an n x n x 1 lattice (no-slip walls, the lid y = n moving at
// `lid`), tau from Re = lid n / nu, run for `transits` lid transits (n / lid steps each).
struct CavitySetup {
  int n = 64;
  int reynolds = 100;
  double lid = 0.1;  // lattice units
  lbm::Collision collision = lbm::Collision::kTrt;
  lbm::Precision precision = lbm::Precision::kDouble;
  double transits = 40;
};

// Largest |u/U - Ghia| over the table's points (linear in y between node centres, the centre
// line x = 1/2 halfway between the two middle node columns). Throws NumericalError on blow-up.
double cavity_ghia_deviation(const CavitySetup& setup);

}  // namespace rwmi::pareto
