# Unit tests of solver/shape: one executable per test_*.cpp; the mesher's test also links
# rwmi_shape_mesh (VTK), the others only rwmi_shape.
if(NOT TARGET rwmi_shape)
  return()
endif()
file(GLOB RWMI_SHAPE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${RWMI_SHAPE_TESTS})
  get_filename_component(name ${src} NAME_WE)
  rwmi_add_test(shape_${name} SOURCES ${src} DEPS rwmi::shape LABELS unit)
endforeach()
if(TARGET shape_test_surface_mesh)
  target_link_libraries(shape_test_surface_mesh PRIVATE rwmi::shape_mesh)
endif()
