# Image-regression tests (owned by the visualisation engineer).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/tests.cmake)
endif()
