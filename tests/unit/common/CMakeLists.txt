rwmi_add_test(test_common SOURCES test_rng.cpp test_parallel.cpp test_errors.cpp
  DEPS rwmi::common LABELS unit)
