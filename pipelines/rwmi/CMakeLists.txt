# The rwmi command-line program. Each subcommand lives in its own <name>_command.cpp and is
# registered in registry_command.cpp.
file(GLOB RWMI_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cpp)
add_executable(rwmi main.cpp ${RWMI_COMMAND_SOURCES})
target_link_libraries(rwmi PRIVATE rwmi_options CLI11::CLI11)
foreach(lib scene io rwm lbm dem imaging coupling vis)
  if(TARGET rwmi_${lib})
    target_link_libraries(rwmi PRIVATE rwmi::${lib})
  endif()
endforeach()
target_compile_definitions(rwmi PRIVATE RWMI_VERSION="${PROJECT_VERSION}")
# Exported symbols: the OSMesa glue in vis/ interposes glX* functions (see vis/).
set_target_properties(rwmi PROPERTIES ENABLE_EXPORTS ON
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
