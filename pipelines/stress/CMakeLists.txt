# `rwmi study stress` (issue 15, "Stability stress"): the DEM step against its critical step
# and the random-walk step against the gap between bodies. Entry points in dem_stress.hpp and
# walk_stress.hpp; the scene guards of `rwmi check` in stress_guard.hpp.
if(NOT TARGET rwmi_coupling OR NOT TARGET rwmi_vis OR NOT TARGET rwmi_scene)
  return()
endif()
rwmi_add_module(stress
  SOURCES stress_output.cpp stress_guard.cpp dem_collision.cpp dem_pack.cpp dem_stress.cpp walk_gap.cpp
    walk_stress.cpp
  DEPS rwmi::common rwmi::io rwmi::rwm rwmi::dem rwmi::shape rwmi::coupling rwmi::scene
    rwmi::vis Eigen3::Eigen)
target_compile_definitions(rwmi_stress PRIVATE
  RWMI_STRESS_PARTICLES_DIR="${PROJECT_SOURCE_DIR}/data/particles")
vtk_module_autoinit(TARGETS rwmi_stress MODULES VTK::RenderingOpenGL2 VTK::RenderingFreeType
  VTK::InteractionStyle VTK::RenderingContextOpenGL2)
