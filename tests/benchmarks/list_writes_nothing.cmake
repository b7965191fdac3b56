# Test: rwmi-bench writes no bench.csv when it produces no rows (--benchmark_list_tests, a
# filter that matches nothing), and listing still lists. Run with -DBENCH=<rwmi-bench>
# -DDIR=<scratch directory>.
file(REMOVE_RECURSE "${DIR}")
file(MAKE_DIRECTORY "${DIR}")
execute_process(COMMAND "${BENCH}" --benchmark_list_tests WORKING_DIRECTORY "${DIR}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE listing)
if(NOT rc EQUAL 0 OR NOT listing MATCHES "dem/dense_4point_1e3/threads:1")
  message(FATAL_ERROR "rwmi-bench --benchmark_list_tests failed (exit ${rc}):\n${listing}")
endif()
execute_process(COMMAND "${BENCH}" --benchmark_filter=^no_such_benchmark$ --csv empty.csv
  WORKING_DIRECTORY "${DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rwmi-bench with an empty filter failed (exit ${rc}):\n${out}${err}")
endif()
file(GLOB written "${DIR}/*")
if(written)
  message(FATAL_ERROR "rwmi-bench wrote files without rows: ${written}")
endif()
