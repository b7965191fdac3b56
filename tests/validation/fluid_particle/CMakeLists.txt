# Fluid-particle validations through the scene time loop (issue 11, validations 4-6): ten Cate
# et al. (2002) settling sphere, Jeffery orbit, shapes A-C settling broadside. Two tiers that
# differ in the lattice sizes (label quick: CI, label full: finer).
set(FLUID_PARTICLE_SOURCES settling_sphere.cpp jeffery_orbit.cpp shape_settling.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/../rwm/validation_output.cpp)
foreach(tier quick full)
  rwmi_add_test(test_fluid_particle_validation_${tier} SOURCES ${FLUID_PARTICLE_SOURCES}
    tier_${tier}.cpp DEPS rwmi::scene rwmi::pareto LABELS ${tier})
  target_compile_definitions(test_fluid_particle_validation_${tier} PRIVATE
    RWMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# The flat stone D on the §4 quick lattice: its spin stays bounded with the averaged
# hydrodynamic force (numerics.hydro_force_average), and grows without it.
rwmi_add_test(fluid_particle_validation_thin_stone SOURCES test_thin_stone.cpp
  DEPS rwmi::scene LABELS quick)
target_compile_definitions(fluid_particle_validation_thin_stone PRIVATE
  RWMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
