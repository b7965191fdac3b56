# Metaball-Imaging (surface mesh -> control points and weights), mesh I/O and shape features.
# Uses the shape module and its mesher; independent of the DEM.
rwmi_add_module(imaging
  SOURCES mesh_io.cpp mesh_readers.cpp shape_features.cpp metaball_imaging.cpp
          release_orientation.cpp
  DEPS rwmi::shape rwmi::shape_mesh VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore
       VTK::FiltersGeneral VTK::FiltersModeling VTK::IOXML VTK::IOGeometry VTK::IOPLY)
