#include "solver/common/units.hpp"

#include "solver/common/error.hpp"

namespace rwmi {

std::string Units::describe() const {
  return "units: dx = " + format_number(dx) + " m, dt = " + format_number(dt) +
         " s, rho = " + format_number(rho) +
         " kg/m^3 (1 lattice velocity = " + format_number(dx / dt) + " m/s)";
}

}  // namespace rwmi
