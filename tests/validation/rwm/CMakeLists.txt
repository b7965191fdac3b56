# Random-walk solute validation (paper §3.1): the same tests in two tiers that differ only in
# the particle counts (tier_quick.cpp: CI, label quick; tier_full.cpp: paper sizes, label full).
set(RWM_VALIDATION_SOURCES validate_point_source.cpp validate_walls.cpp validation_output.cpp)
rwmi_add_test(test_rwm_validation_quick SOURCES ${RWM_VALIDATION_SOURCES} tier_quick.cpp
  DEPS rwmi::rwm rwmi::pareto LABELS quick)
rwmi_add_test(test_rwm_validation_full SOURCES ${RWM_VALIDATION_SOURCES} tier_full.cpp
  DEPS rwmi::rwm rwmi::pareto LABELS full)
