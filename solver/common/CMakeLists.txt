rwmi_add_module(common
  SOURCES error.cpp log.cpp parallel.cpp progress.cpp units.cpp
  DEPS Eigen3::Eigen OpenMP::OpenMP_CXX)
target_include_directories(rwmi_common SYSTEM PUBLIC ${RANDOM123_INCLUDE_DIR})
