# Imaging: mesh I/O, shape features (Table 1), Metaball-Imaging of the bunny. (The metaball
# surface mesher is tested in tests/unit/shape.)
if(NOT TARGET rwmi_imaging)
  return()
endif()
rwmi_add_test(imaging_test_mesh_io SOURCES test_mesh_io.cpp test_mesh_readers.cpp
  DEPS rwmi::imaging LABELS unit)
rwmi_add_test(imaging_test_shape_features SOURCES test_shape_features.cpp
  DEPS rwmi::imaging LABELS quick)
rwmi_add_test(imaging_test_metaball_imaging SOURCES test_metaball_imaging.cpp
  DEPS rwmi::imaging LABELS quick)
rwmi_add_test(imaging_test_release_orientation SOURCES test_release_orientation.cpp
  DEPS rwmi::imaging LABELS unit)
foreach(t imaging_test_shape_features imaging_test_metaball_imaging imaging_test_release_orientation)
  target_compile_definitions(${t} PRIVATE RWMI_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endforeach()
# Search tool for particle C's parameters (docs/shapes.md); not a test, not built by default.
add_executable(imaging_tool_search_c EXCLUDE_FROM_ALL tools/search_particle_c.cpp)
target_link_libraries(imaging_tool_search_c PRIVATE rwmi::imaging)
