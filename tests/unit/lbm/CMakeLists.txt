# One test executable per tests/unit/lbm/test_*.cpp.
if(NOT TARGET rwmi_lbm)
  return()
endif()
file(GLOB RWMI_LBM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${RWMI_LBM_TESTS})
  get_filename_component(name ${src} NAME_WE)
  rwmi_add_test(lbm_${name} SOURCES ${src} DEPS rwmi::lbm LABELS unit)
endforeach()
