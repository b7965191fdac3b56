# One test executable per tests/unit/dem/test_*.cpp.
file(GLOB RWMI_DEM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(NOT TARGET rwmi_dem)
  return()
endif()
foreach(src ${RWMI_DEM_TESTS})
  get_filename_component(name ${src} NAME_WE)
  rwmi_add_test(dem_${name} SOURCES ${src} DEPS rwmi::dem LABELS unit)
endforeach()
# The head-on restitution runs the pareto study's binary collision (dem_reference_cases.hpp).
target_link_libraries(dem_test_contact_law PRIVATE rwmi::pareto)
