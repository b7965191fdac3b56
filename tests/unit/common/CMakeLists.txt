rwmi_add_test(test_common SOURCES test_block_decomposition.cpp test_exact_sum.cpp test_rng.cpp test_parallel.cpp test_errors.cpp
  test_input_guards.cpp
  DEPS rwmi::common LABELS unit)
