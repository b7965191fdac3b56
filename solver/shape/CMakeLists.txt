# The metaball particle shape (paper Eq. 3): value, gradient, Hessian, bounds, crossings,
# projection, fits, mass properties, shape files, the sphero-metaball core. Depends only on
# common (no VTK), so dem, imaging and the couplings can use it without each other.
rwmi_add_module(shape
  SOURCES metaball.cpp metaball_fit.cpp mass_properties.cpp shape_file.cpp sphero_metaball.cpp
  DEPS rwmi::common nlohmann_json::nlohmann_json)
# The one surface mesher of a metaball (f = 1 as a triangle mesh), used by scene body output,
# imaging, vis, the image tests and the benchmarks. Its own target so that rwmi_shape and
# rwmi_dem stay VTK-free; non-rendering VTK modules only.
rwmi_add_module(shape_mesh
  SOURCES surface_mesh.cpp
  DEPS rwmi::shape VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore)
