rwmi_add_test(test_coupling SOURCES test_fluid_solute.cpp test_solid_fraction.cpp
              DEPS rwmi::coupling LABELS unit)
rwmi_add_test(coupling_test_solute_particle SOURCES test_solute_particle.cpp
  DEPS rwmi::coupling LABELS unit)
target_compile_definitions(coupling_test_solute_particle PRIVATE
  RWMI_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
rwmi_add_test(coupling_test_fluid_particle SOURCES test_fluid_particle.cpp
  DEPS rwmi::coupling LABELS unit)
target_compile_definitions(coupling_test_fluid_particle PRIVATE
  RWMI_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
rwmi_add_test(coupling_test_coupled_stability SOURCES test_coupled_stability.cpp
  DEPS rwmi::coupling LABELS unit)
