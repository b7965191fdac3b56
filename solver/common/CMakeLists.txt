# The world of ranks: MPI_COMM_WORLD when MPI is found (and RWMI_MPI is ON), else one rank.
if(RWMI_MPI AND MPI_CXX_FOUND)
  set(RWMI_WORLD_SOURCE mpi_communicator.cpp)
else()
  set(RWMI_WORLD_SOURCE serial_world.cpp)
endif()
rwmi_add_module(common
  SOURCES block_decomposition.cpp communicator.cpp error.cpp exact_sum.cpp halo_exchange.cpp huge_pages.cpp json_text.cpp log.cpp parallel.cpp memory.cpp progress.cpp state_buffer.cpp temporary_name.cpp units.cpp ${RWMI_WORLD_SOURCE}
  DEPS Eigen3::Eigen OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
target_include_directories(rwmi_common SYSTEM PUBLIC ${RANDOM123_INCLUDE_DIR})
if(RWMI_MPI AND MPI_CXX_FOUND)
  target_link_libraries(rwmi_common PRIVATE MPI::MPI_CXX)
endif()
