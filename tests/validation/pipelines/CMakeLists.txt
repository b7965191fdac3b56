# The random-walk, DEM and coupled cases of the pareto study (issue 15) at their tiny sweep,
# run directly: stable, errors bounded, the trade-offs (about 15 s).
if(TARGET rwmi_pareto)
  rwmi_add_test(test_pareto_cases SOURCES test_pareto_cases.cpp DEPS rwmi::pareto LABELS quick)
endif()

# The paper's §4 study as a process (issue 14): `rwmi study oscillator --quick` for all five
# shapes, full tier only (minutes).
if(NOT TARGET rwmi)
  return()
endif()
add_executable(oscillator_study_full test_oscillator_study.cpp)
target_link_libraries(oscillator_study_full PRIVATE GTest::gtest_main)
target_compile_definitions(oscillator_study_full PRIVATE RWMI_BINARY="$<TARGET_FILE:rwmi>")
target_include_directories(oscillator_study_full PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(oscillator_study_full rwmi)
gtest_discover_tests(oscillator_study_full PROPERTIES LABELS full TIMEOUT 3600
  ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE" DISCOVERY_TIMEOUT 60)
