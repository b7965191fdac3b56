# Test tiers (ctest labels):
#   unit        fast unit tests                       (CI)
#   quick       quick validation tier                 (CI)
#   full        full validation tier, slow            (not in CI: ctest -L full)
#   image       image-regression tests                (CI)
# rwmi_add_test(NAME SOURCES... DEPS... LABELS...) builds one GoogleTest executable.
# Tests run with OMP_WAIT_POLICY=PASSIVE: `ctest -j2` runs two test processes with two OpenMP
# threads each on two cores, and threads that spin at a barrier (libgomp's default) take the
# core the other process's worker needs -- a coupled validation case then took 38 s instead of
# 3 s. Passive waiting sleeps instead; the results do not depend on it.
function(rwmi_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE"
                       DISCOVERY_TIMEOUT 60)
endfunction()

foreach(dir unit validation regression_image benchmarks fuzz mpi)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
