rwmi_add_test(test_scene SOURCES test_scene_parser.cpp test_time_loop.cpp test_lbm_scene.cpp
  DEPS rwmi::scene LABELS unit)
