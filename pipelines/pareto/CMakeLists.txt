# `rwmi study pareto` (issue 15): run time against error for every validated case. Each
# method's cases live in pareto_cases_<method>.cpp; every .cpp of this folder is part of it.
if(NOT TARGET rwmi_coupling OR NOT TARGET rwmi_vis)
  return()
endif()
file(GLOB RWMI_PARETO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT RWMI_PARETO_SOURCES)
  return()
endif()
rwmi_add_module(pareto
  SOURCES ${RWMI_PARETO_SOURCES}
  DEPS rwmi::common rwmi::io rwmi::lbm rwmi::rwm rwmi::dem rwmi::shape rwmi::coupling
    rwmi::scene rwmi::vis Eigen3::Eigen)
vtk_module_autoinit(TARGETS rwmi_pareto MODULES VTK::RenderingOpenGL2 VTK::RenderingFreeType
  VTK::InteractionStyle VTK::RenderingContextOpenGL2)
