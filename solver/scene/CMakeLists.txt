rwmi_add_module(scene
  SOURCES json_reader.cpp module_plan.cpp output_schedule.cpp scene.cpp scene_output.cpp
          scene_parser.cpp simulation.cpp particles_parser.cpp particle_system.cpp body_output.cpp
  DEPS rwmi::common rwmi::io rwmi::rwm rwmi::lbm rwmi::shape_mesh rwmi::dem rwmi::coupling rwmi::vis
       nlohmann_json::nlohmann_json)
