# Distributed runs (issue 17): built and run only where MPI is (RWMI_MPI and libopenmpi-dev).
# Each check runs on 2 and on 4 ranks (oversubscribed on a 2-core machine), one thread each.
if(NOT (RWMI_MPI AND MPI_CXX_FOUND))
  return()
endif()

add_executable(test_distributed_equivalence test_distributed_equivalence.cpp)
target_link_libraries(test_distributed_equivalence PRIVATE rwmi::scene GTest::gtest_main)
target_compile_definitions(test_distributed_equivalence PRIVATE
  RWMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(rwmi_compare_outputs compare_outputs.cpp)
target_link_libraries(rwmi_compare_outputs PRIVATE rwmi_options VTK::IOXML VTK::CommonDataModel)

# mpiexec as root (CI) needs Open MPI's two consent variables; --oversubscribe lets 4 ranks
# share 2 cores. The shared-memory transport's single-copy mode (cross-memory attach) needs
# ptrace rights that a container may not grant: the tests use plain copies.
set(RWMI_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE;OMPI_MCA_btl_vader_single_copy_mechanism=none")
# Under the sanitizers (scripts/dev sanitize) Open MPI's own start-up allocations are reported
# as leaks from plug-ins it has unloaded (no symbol to suppress them by): leak checking is off
# for these tests; address and undefined-behaviour checks stay on.
if(RWMI_SANITIZE)
  list(APPEND RWMI_MPI_ENV "ASAN_OPTIONS=abort_on_error=1:detect_leaks=0:strict_string_checks=1")
endif()
foreach(ranks 2 4)
  add_test(NAME mpi.equivalence.${ranks}_ranks
    COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${ranks}
            $<TARGET_FILE:test_distributed_equivalence>)
  set_tests_properties(mpi.equivalence.${ranks}_ranks PROPERTIES LABELS "unit;mpi"
    ENVIRONMENT "${RWMI_MPI_ENV}" TIMEOUT 600)
  # Two scenes: the fluid and the solute (lbm_solute.json), and with moving bodies in both
  # (coupled.json, tests named mpi.coupled.*).
  foreach(scene lbm_solute coupled)
    if(scene STREQUAL "coupled")
      set(prefix mpi.coupled)
    else()
      set(prefix mpi)
    endif()
    set(scene_file ${CMAKE_CURRENT_SOURCE_DIR}/${scene}.json)
    # The command line: mpirun -np N rwmi run, its .pvti / .pvtp / .pvd read back by VTK's
    # parallel readers and compared with the one-rank run's files (and bodies.csv).
    add_test(NAME ${prefix}.run_outputs.${ranks}_ranks
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_run_outputs.sh $<TARGET_FILE:rwmi>
              $<TARGET_FILE:rwmi_compare_outputs> ${MPIEXEC_EXECUTABLE} ${ranks} ${scene_file}
              ${CMAKE_CURRENT_BINARY_DIR}/${scene}_run_${ranks})
    set_tests_properties(${prefix}.run_outputs.${ranks}_ranks PROPERTIES LABELS "unit;mpi"
      ENVIRONMENT "${RWMI_MPI_ENV}" TIMEOUT 600)
    # Snapshots composited on rank 0, and a run cut at 200 steps and restarted from its
    # per-rank checkpoints: byte-identical to the run on one rank / in one go.
    foreach(check snapshots restart)
      add_test(NAME ${prefix}.${check}.${ranks}_ranks
        COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_${check}.sh $<TARGET_FILE:rwmi>
                ${MPIEXEC_EXECUTABLE} ${ranks} ${scene_file}
                ${CMAKE_CURRENT_BINARY_DIR}/${scene}_${check}_${ranks})
      set_tests_properties(${prefix}.${check}.${ranks}_ranks PROPERTIES LABELS "unit;mpi"
        ENVIRONMENT "${RWMI_MPI_ENV}" TIMEOUT 600)
    endforeach()
  endforeach()
endforeach()
add_test(NAME mpi.refusals
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_refusals.sh $<TARGET_FILE:rwmi> ${MPIEXEC_EXECUTABLE}
          ${CMAKE_CURRENT_SOURCE_DIR}/lbm_solute.json ${CMAKE_CURRENT_BINARY_DIR}/refusals)
set_tests_properties(mpi.refusals PROPERTIES LABELS "unit;mpi" ENVIRONMENT "${RWMI_MPI_ENV}"
  TIMEOUT 120)

# ParaView 5.11 opens the 2-rank run's .pvd / .pvti / .pvtp series (full tier: scripts/dev full
# installs ParaView; skipped without it).
add_test(NAME mpi.paraview_opens_the_parallel_series
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_paraview.sh $<TARGET_FILE:rwmi> ${MPIEXEC_EXECUTABLE}
          ${CMAKE_CURRENT_SOURCE_DIR}/lbm_solute.json ${CMAKE_CURRENT_BINARY_DIR}/paraview)
set_tests_properties(mpi.paraview_opens_the_parallel_series PROPERTIES LABELS "full;mpi"
  ENVIRONMENT "${RWMI_MPI_ENV}" TIMEOUT 600)
