rwmi_add_test(test_coupling SOURCES test_fluid_solute.cpp DEPS rwmi::coupling LABELS unit)
