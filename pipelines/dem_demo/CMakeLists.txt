# rwmi-dem-demo: the dry DEM demo (pipelines/dem_demo/dem_pour.json). Needs the dem, imaging
# (surface meshes) and io (.pvd) modules.
if(NOT TARGET rwmi_dem OR NOT TARGET rwmi_imaging OR NOT TARGET rwmi_io)
  return()
endif()
add_executable(rwmi-dem-demo dem_demo.cpp)
target_link_libraries(rwmi-dem-demo PRIVATE rwmi_options rwmi::dem rwmi::imaging rwmi::io
  nlohmann_json::nlohmann_json VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::IOXML)
set_target_properties(rwmi-dem-demo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(RWMI_BUILD_TESTS)
  # CI variant: 30 particles; the demo exits non-zero unless they come to rest above the floor
  # with small overlaps and decayed kinetic energy.
  add_test(NAME dem_demo_small
    COMMAND rwmi-dem-demo ${PROJECT_SOURCE_DIR}/pipelines/dem_demo/dem_pour.json --particles 30
            --box 0.05 --duration 1.0 --check --out ${PROJECT_BINARY_DIR}/test-output/dem_demo_small
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(dem_demo_small PROPERTIES LABELS quick TIMEOUT 300)
endif()
