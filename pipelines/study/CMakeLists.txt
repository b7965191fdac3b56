# The studies behind `rwmi study ...`: the dispersion analysis of the oscillating bed
# (paper §4: σ(t) from the z-profiles, Eq. 38-40, Table 1, Spearman heat map).
if(NOT TARGET rwmi_imaging OR NOT TARGET rwmi_vis)
  return()
endif()
rwmi_add_module(study
  SOURCES csv_table.cpp realization_files.cpp profile_fit.cpp dispersion_fit.cpp spearman.cpp
    study_tables.cpp study_charts.cpp oscillator_analysis.cpp
  DEPS rwmi::common rwmi::io rwmi::shape rwmi::imaging rwmi::vis Eigen3::Eigen)
# Where `rwmi study` finds data/particles/<shape>.json when no shape file is given.
target_compile_definitions(rwmi_study PRIVATE
  RWMI_STUDY_PARTICLES_DIR="${PROJECT_SOURCE_DIR}/data/particles")
# The heat map's text actors need VTK's FreeType text renderer registered in this library too.
vtk_module_autoinit(TARGETS rwmi_study MODULES VTK::RenderingOpenGL2 VTK::RenderingFreeType
  VTK::InteractionStyle VTK::RenderingContextOpenGL2)
