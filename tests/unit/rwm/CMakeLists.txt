rwmi_add_test(test_rwm
  SOURCES test_normal_batch.cpp test_random_walk.cpp test_velocity_samplers.cpp
          test_concentration.cpp test_sources.cpp test_step_guards.cpp
  DEPS rwmi::rwm LABELS unit)
