# Test tiers (ctest labels):
#   unit        fast unit tests                       (CI)
#   quick       quick validation tier                 (CI)
#   full        full validation tier, slow            (not in CI: ctest -L full)
#   image       image-regression tests                (CI)
# rwmi_add_test(NAME SOURCES... DEPS... LABELS...) builds one GoogleTest executable.
function(rwmi_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

foreach(dir unit validation regression_image benchmarks)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
