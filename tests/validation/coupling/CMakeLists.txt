# Solute-body validation (issue 12).
# Validation 3: a point source near a large sphere vs the method of images, a shell source
# around a sphere of radius ~ sqrt(2 D t) vs an independent finite-volume reference
# (radial_reference.cpp, checked on its own by test_radial_reference). Two tiers that differ
# only in the particle counts (label quick: CI, label full: larger).
set(COUPLING_VALIDATION_OUTPUT ${CMAKE_CURRENT_SOURCE_DIR}/../rwm/validation_output.cpp)
rwmi_add_test(test_coupling_reference SOURCES radial_reference.cpp test_radial_reference.cpp
  DEPS rwmi::common LABELS quick)
set(COUPLING_VALIDATION_SOURCES coupled_walk.cpp radial_reference.cpp
    validate_sphere_images.cpp validate_sphere_shell.cpp ${COUPLING_VALIDATION_OUTPUT})
rwmi_add_test(test_coupling_validation_quick SOURCES ${COUPLING_VALIDATION_SOURCES}
  tier_quick.cpp DEPS rwmi::coupling LABELS quick)
rwmi_add_test(test_coupling_validation_full SOURCES ${COUPLING_VALIDATION_SOURCES}
  tier_full.cpp DEPS rwmi::coupling LABELS full)

# Validations 4 and 5, through the scene time loop: a body driven through a solute cloud, and
# thread-count bit identity of a coupled scene.
rwmi_add_test(coupling_validation_driven_body SOURCES test_driven_body.cpp
  DEPS rwmi::scene LABELS quick)
target_compile_definitions(coupling_validation_driven_body PRIVATE
  RWMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Fluid-particle validations (issue 11): Zick & Homsy array drag, Galilean invariance of a
# moving sphere, a spinning sphere's torque, a sphere between two walls. Two tiers that differ
# in the sizes (label quick: CI, label full: larger). Run with passive OpenMP waiting: their
# lattices are small (10^4-10^5 nodes), so a step is a chain of short parallel regions, and
# under ctest -j2 on 2 cores (oversubscribed) libgomp's spinning threads cost 10-20x the work
# (docs/fluid_particle.md "Cost note"); the physics asserted does not depend on it.
set(FP_VALIDATION_SOURCES validate_sphere_array.cpp validate_galilean.cpp
    validate_rotating_sphere.cpp validate_sphere_between_walls.cpp
    ${COUPLING_VALIDATION_OUTPUT})
foreach(tier quick full)
  set(name coupling_validation_fluid_particle_${tier})
  add_executable(${name} ${FP_VALIDATION_SOURCES} fp_tier_${tier}.cpp)
  target_link_libraries(${name} PRIVATE rwmi::coupling rwmi::pareto GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS ${tier} ENVIRONMENT OMP_WAIT_POLICY=passive
    DISCOVERY_TIMEOUT 60)
endforeach()

# The coupled stability table against its measurement (issue 15, pipelines/stability).
if(TARGET rwmi_stability)
  rwmi_add_test(coupling_validation_stability_table SOURCES test_coupled_stability_table.cpp
    DEPS rwmi::stability LABELS quick)
endif()
