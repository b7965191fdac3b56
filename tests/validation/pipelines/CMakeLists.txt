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

# `rwmi study pareto` on the LBM cases (issue 15): the tiny sweep in the quick tier (seconds),
# the --quick sweep in the full tier (minutes: the LBM cases, then every case of every method).
add_executable(pareto_study_quick test_pareto_study.cpp)
add_executable(pareto_study_full test_pareto_study.cpp)
target_compile_definitions(pareto_study_full PRIVATE RWMI_PARETO_FULL_TIER=1)
foreach(t pareto_study_quick pareto_study_full)
  target_link_libraries(${t} PRIVATE GTest::gtest_main)
  target_compile_definitions(${t} PRIVATE RWMI_BINARY="$<TARGET_FILE:rwmi>")
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(${t} rwmi)
endforeach()
gtest_discover_tests(pareto_study_quick PROPERTIES LABELS quick TIMEOUT 600
  ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE" DISCOVERY_TIMEOUT 60)
gtest_discover_tests(pareto_study_full PROPERTIES LABELS full TIMEOUT 3600
  ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE" DISCOVERY_TIMEOUT 60)
