# Unit tests of vis/: one executable per test_*.cpp. They render, so they export the glX
# interposition symbols (ENABLE_EXPORTS; rwmi::vis also adds the exact linker flags).
if(NOT TARGET rwmi_vis)
  return()
endif()
file(GLOB RWMI_VIS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${RWMI_VIS_TESTS})
  get_filename_component(name ${src} NAME_WE)
  if(name STREQUAL "test_paraview")
    continue()
  endif()
  rwmi_add_test(vis_${name} SOURCES ${src} DEPS rwmi::vis rwmi::shape_mesh LABELS unit)
  set_target_properties(vis_${name} PROPERTIES ENABLE_EXPORTS ON)
  target_compile_definitions(vis_${name} PRIVATE
    RWMI_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_paraview.cpp)
  rwmi_add_test(vis_test_paraview SOURCES test_paraview.cpp DEPS rwmi::vis LABELS full)
  set_target_properties(vis_test_paraview PROPERTIES ENABLE_EXPORTS ON)
endif()
# rwmi chart / movie / panel end to end (needs the rwmi executable).
if(TARGET rwmi)
  add_test(NAME vis_cli_chart_movie_panel
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:rwmi>)
  set_tests_properties(vis_cli_chart_movie_panel PROPERTIES LABELS unit TIMEOUT 120)
endif()
