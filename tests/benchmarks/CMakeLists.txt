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
