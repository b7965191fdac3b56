# Metaball-Imaging, metaball surface meshes and shape features (uses VTK; solver/dem stays
# VTK-free).
rwmi_add_module(imaging
  SOURCES metaball_surface.cpp mesh_io.cpp shape_features.cpp metaball_imaging.cpp
  DEPS rwmi::dem VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::FiltersGeneral
       VTK::FiltersModeling VTK::IOXML VTK::IOGeometry VTK::IOPLY)
