rwmi_add_test(test_coupling SOURCES test_fluid_solute.cpp test_solid_fraction.cpp
              DEPS rwmi::coupling LABELS unit)
