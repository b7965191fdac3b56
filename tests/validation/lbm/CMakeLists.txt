# LBM validation: quick tier (CI, label quick) and full tier (label full, ctest -L full).
if(NOT TARGET rwmi_lbm)
  return()
endif()
# Taylor-Green, Poiseuille and the cavity run the Pareto study's reference cases
# (pipelines/pareto/lbm_reference_cases.hpp): their set-up and the Ghia table exist once.
rwmi_add_test(lbm_validation_quick
  SOURCES test_shear_wave.cpp test_taylor_green.cpp test_poiseuille.cpp test_cavity.cpp
          test_boundaries.cpp
  DEPS rwmi::lbm rwmi::pareto LABELS quick)
rwmi_add_test(lbm_validation_full SOURCES test_stability_map.cpp DEPS rwmi::lbm LABELS full)
