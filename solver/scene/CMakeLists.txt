# Scene files, the module plan and the staged time loop. Links no renderer: vis/ observes a run
# through solver/scene/observer.hpp (tests/unit/scene checks the target graph).
rwmi_add_module(scene
  SOURCES distribution.cpp gathered_step.cpp json_reader.cpp module_plan.cpp output_schedule.cpp scene.cpp scene_output.cpp
          scene_parser.cpp simulation.cpp particles_parser.cpp particle_system.cpp body_output.cpp
          body_series.cpp body_velocity_estimate.cpp
          render_settings.cpp stage_table.cpp run_summary.cpp observer.cpp run.cpp run_checkpoint.cpp simulation_checkpoint.cpp
          fluid_parser.cpp solute_parser.cpp boundary_height.cpp boundary_observer.cpp
          dispersion_observer.cpp
  DEPS rwmi::common rwmi::io rwmi::rwm rwmi::lbm rwmi::shape_mesh rwmi::dem rwmi::coupling rwmi::imaging
       nlohmann_json::nlohmann_json)
