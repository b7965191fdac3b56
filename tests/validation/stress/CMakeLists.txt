# Stability stress (issue 15, pipelines/stress): the DEM step against the critical step and the
# random walk near bodies against its step length. Quick tier: single settings around the
# measured limits (seconds); full tier: the whole sweep of `rwmi study stress`.
if(NOT TARGET rwmi_stress)
  return()
endif()
rwmi_add_test(stress_validation_quick SOURCES test_stress_quick.cpp DEPS rwmi::stress
  LABELS quick)
add_executable(stress_validation_full test_stress_full.cpp)
target_link_libraries(stress_validation_full PRIVATE rwmi::stress GTest::gtest_main)
gtest_discover_tests(stress_validation_full PROPERTIES LABELS full TIMEOUT 7200
  ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE" DISCOVERY_TIMEOUT 60)
