# `rwmi study stability` (issue 15, "Stability stress"): stress tests of the methods' numerical
# stability. The coupled part: the largest stable lattice velocity of a driven sphere per tau,
# collision operator and bounce-back rule (driven_sphere_stability.hpp), written as CSV, heat
# maps and a table (coupled_map.hpp).
if(NOT TARGET rwmi_coupling OR NOT TARGET rwmi_study)
  return()
endif()
rwmi_add_module(stability
  SOURCES driven_sphere_stability.cpp coupled_map.cpp
  DEPS rwmi::common rwmi::lbm rwmi::coupling rwmi::scene rwmi::io rwmi::study)
