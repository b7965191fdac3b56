# DEM: metaball shapes (shape engineer: metaball*, sphero*, mass_properties*, shape*) and
# dynamics (DEM engineer: rigid_body*, integrator*, contact*, broad_phase*, wall*, forces*).
file(GLOB RWMI_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(RWMI_DEM_SOURCES)
  rwmi_add_module(dem SOURCES ${RWMI_DEM_SOURCES} DEPS rwmi::common)
endif()
