# Off-screen visualisation (OSMesa, no X server): snapshots, movies, panels, charts.
# See vis/offscreen.cpp for the OSMesa glue and docs/vis.md for the user-facing side.
find_library(RWMI_OSMESA_LIBRARY NAMES OSMesa REQUIRED)
find_path(RWMI_OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
add_library(rwmi_osmesa INTERFACE)
target_link_libraries(rwmi_osmesa INTERFACE ${RWMI_OSMESA_LIBRARY} ${CMAKE_DL_LIBS})
target_include_directories(rwmi_osmesa SYSTEM INTERFACE ${RWMI_OSMESA_INCLUDE_DIR})
# The glX* functions defined in offscreen.cpp must be exported from every executable that
# renders so that they interpose on libGLX's (offscreen.cpp explains why). This puts them in
# the dynamic symbol table of any executable linking rwmi::vis, whatever its ENABLE_EXPORTS.
target_link_options(rwmi_osmesa INTERFACE
  "LINKER:--export-dynamic-symbol=glXGetProcAddressARB"
  "LINKER:--export-dynamic-symbol=glXGetProcAddress"
  "LINKER:--export-dynamic-symbol=glXGetCurrentDisplay"
  "LINKER:--export-dynamic-symbol=glXQueryVersion"
  "LINKER:--export-dynamic-symbol=glXGetClientString")

set(RWMI_VIS_SOURCES offscreen.cpp snapshot.cpp snapshot_pipeline.cpp snapshot_observer.cpp colormap.cpp
  chart.cpp boundary_chart.cpp movie.cpp panel.cpp image_compare.cpp)

# OSMesa comes first so that libOSMesa precedes libGL in the executables' search order.
rwmi_add_module(vis SOURCES ${RWMI_VIS_SOURCES}
  DEPS rwmi_osmesa rwmi::common rwmi::scene nlohmann_json::nlohmann_json
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::CommonTransforms
  VTK::FiltersCore VTK::FiltersGeneral VTK::FiltersGeometry VTK::FiltersSources
  VTK::ImagingCore VTK::IOImage VTK::IOXML VTK::IOOggTheora
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::RenderingFreeType VTK::RenderingAnnotation
  VTK::ChartsCore VTK::ViewsContext2D VTK::RenderingContextOpenGL2)
vtk_module_autoinit(TARGETS rwmi_vis MODULES VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle
  VTK::RenderingContextOpenGL2)
