# D3Q19 lattice Boltzmann fluid solver (paper §2.3).
rwmi_add_module(lbm
  SOURCES lbm_config.cpp lbm_solver.cpp lattice_solver_float.cpp lattice_solver_double.cpp
  DEPS rwmi::common)
