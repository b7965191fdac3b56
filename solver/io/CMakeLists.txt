rwmi_add_module(io
  SOURCES atomic_file.cpp checkpoint.cpp csv_series.cpp parallel_vtk.cpp pvd_collection.cpp vtk_writers.cpp
  DEPS rwmi::common VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
