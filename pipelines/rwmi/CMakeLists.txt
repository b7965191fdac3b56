# The rwmi command-line program. Each subcommand lives in its own <name>_command.cpp and is
# registered in registry_command.cpp.
file(GLOB RWMI_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cpp)

# The embedded default scene: pipelines/scenes/default.json is the single source; CMake
# re-reads it (and regenerates default_scene.cpp) whenever it changes.
set(RWMI_DEFAULT_SCENE_FILE ${PROJECT_SOURCE_DIR}/pipelines/scenes/default.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RWMI_DEFAULT_SCENE_FILE})
file(READ ${RWMI_DEFAULT_SCENE_FILE} RWMI_DEFAULT_SCENE_JSON)
# Its relative paths (the particle shape file) resolve from its folder in the source tree.
get_filename_component(RWMI_DEFAULT_SCENE_DIR ${RWMI_DEFAULT_SCENE_FILE} DIRECTORY)
configure_file(default_scene.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp @ONLY)

# The §4 oscillator scenes of `rwmi study oscillator`, embedded the same way.
foreach(variant "" "_quick")
  set(file ${PROJECT_SOURCE_DIR}/pipelines/scenes/paper_4_oscillator${variant}.json)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
endforeach()
file(READ ${PROJECT_SOURCE_DIR}/pipelines/scenes/paper_4_oscillator.json RWMI_OSCILLATOR_JSON)
file(READ ${PROJECT_SOURCE_DIR}/pipelines/scenes/paper_4_oscillator_quick.json
  RWMI_OSCILLATOR_QUICK_JSON)
configure_file(oscillator_scenes.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/oscillator_scenes.cpp @ONLY)

add_executable(rwmi main.cpp scene_input.cpp scene_run.cpp ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp
  oscillator_runs.cpp ${CMAKE_CURRENT_BINARY_DIR}/oscillator_scenes.cpp ${RWMI_COMMAND_SOURCES})
target_link_libraries(rwmi PRIVATE rwmi_options CLI11::CLI11)
foreach(lib scene io rwm lbm shape shape_mesh dem imaging coupling vis study pareto stability stress)
  if(TARGET rwmi_${lib})
    target_link_libraries(rwmi PRIVATE rwmi::${lib})
  endif()
endforeach()
target_compile_definitions(rwmi PRIVATE RWMI_VERSION="${PROJECT_VERSION}")
# Exported symbols: the OSMesa glue in vis/ interposes glX* functions (see vis/).
set_target_properties(rwmi PROPERTIES ENABLE_EXPORTS ON
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
