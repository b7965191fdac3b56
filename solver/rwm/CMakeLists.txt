rwmi_add_module(rwm
  SOURCES concentration.cpp normal_batch.cpp random_walk.cpp solute_domain.cpp
          solute_ledger.cpp solute_particles.cpp solute_sources.cpp velocity_samplers.cpp
  DEPS rwmi::common)
