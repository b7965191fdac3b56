rwmi_add_test(test_scene
  SOURCES test_scene_parser.cpp test_time_loop.cpp test_lbm_scene.cpp test_particle_scene.cpp
          test_render_settings.cpp test_body_outputs.cpp test_body_velocity_estimate.cpp
          test_all_couplings.cpp test_boundary_height.cpp test_scene_guards.cpp
          test_oscillator.cpp
          test_checkpoint.cpp test_distribution.cpp
  DEPS rwmi::scene LABELS unit)
target_compile_definitions(test_scene PRIVATE RWMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
