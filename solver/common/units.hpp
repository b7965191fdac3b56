#pragma once
// Conversion between SI and lattice units. A lattice quantity is the SI quantity divided by
// the matching combination of the length step dx [m], time step dt [s] and reference density
// rho [kg/m^3].
#include <string>

namespace rwmi {

struct Units {
  double dx = 1.0;   // lattice spacing [m]
  double dt = 1.0;   // time step [s]
  double rho = 1.0;  // reference density [kg/m^3]

  double velocity_to_lattice(double u_si) const { return u_si * dt / dx; }
  double velocity_to_si(double u_lb) const { return u_lb * dx / dt; }
  double viscosity_to_lattice(double nu_si) const { return nu_si * dt / (dx * dx); }
  double viscosity_to_si(double nu_lb) const { return nu_lb * dx * dx / dt; }
  double diffusivity_to_lattice(double d_si) const { return viscosity_to_lattice(d_si); }
  double acceleration_to_lattice(double a_si) const { return a_si * dt * dt / dx; }
  double density_to_lattice(double rho_si) const { return rho_si / rho; }
  double force_to_si(double f_lb) const { return f_lb * rho * dx * dx * dx * dx / (dt * dt); }
  double pressure_to_si(double p_lb) const { return p_lb * rho * dx * dx / (dt * dt); }

  // Human-readable summary printed at the start of a run.
  std::string describe() const;
};

}  // namespace rwmi
