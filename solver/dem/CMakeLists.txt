# DEM: rigid bodies, walls, broad phase, contact shapes, detection and laws, integrators. The
# metaball itself lives in solver/shape.
file(GLOB RWMI_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(RWMI_DEM_SOURCES)
  rwmi_add_module(dem SOURCES ${RWMI_DEM_SOURCES} DEPS rwmi::common rwmi::shape)
endif()
