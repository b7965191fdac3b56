# Joins the physics modules (the only place allowed to include both lbm and rwm headers).
rwmi_add_module(coupling
  SOURCES fluid_particle.cpp fluid_particle_map.cpp fluid_solute.cpp solid_fraction.cpp
          solute_particle.cpp solute_step_bodies.cpp fluid_particle_checkpoint.cpp
          coupled_sphere.cpp coupled_stability.cpp
  DEPS rwmi::common rwmi::lbm rwmi::rwm rwmi::shape)
