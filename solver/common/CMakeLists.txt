rwmi_add_module(common
  SOURCES error.cpp huge_pages.cpp json_text.cpp log.cpp parallel.cpp memory.cpp progress.cpp state_buffer.cpp temporary_name.cpp units.cpp
  DEPS Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
target_include_directories(rwmi_common SYSTEM PUBLIC ${RANDOM123_INCLUDE_DIR})
