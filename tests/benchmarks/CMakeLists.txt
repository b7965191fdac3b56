# rwmi-bench: every tests/benchmarks/bench_*.cpp linked into one Google Benchmark executable
# whose runner (bench_main.cpp) prints one table and writes bench.csv.
if(NOT RWMI_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)
file(GLOB RWMI_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(NOT RWMI_BENCH_SOURCES)
  return()
endif()
add_executable(rwmi-bench ${RWMI_BENCH_SOURCES})
target_link_libraries(rwmi-bench PRIVATE rwmi_options benchmark::benchmark)
foreach(lib common scene io rwm lbm shape shape_mesh dem imaging coupling vis)
  if(TARGET rwmi_${lib})
    target_link_libraries(rwmi-bench PRIVATE rwmi::${lib})
  endif()
endforeach()
set_target_properties(rwmi-bench PROPERTIES ENABLE_EXPORTS ON
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# A run without rows (listing, an empty filter) writes no bench.csv.
add_test(NAME rwmi_bench_without_rows_writes_nothing
  COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:rwmi-bench>
    -DDIR=${CMAKE_CURRENT_BINARY_DIR}/without_rows -P ${CMAKE_CURRENT_SOURCE_DIR}/list_writes_nothing.cmake)
set_tests_properties(rwmi_bench_without_rows_writes_nothing PROPERTIES LABELS unit)
# bench_coupling.cpp reads the shape of particle A from data/particles.
target_compile_definitions(rwmi-bench PRIVATE RWMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
