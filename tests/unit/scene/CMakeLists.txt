rwmi_add_test(test_scene SOURCES test_scene_parser.cpp test_time_loop.cpp
  DEPS rwmi::scene LABELS unit)
