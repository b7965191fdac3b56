rwmi_add_test(test_io SOURCES test_io.cpp DEPS rwmi::io LABELS unit)
