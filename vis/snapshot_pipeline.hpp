#pragma once
// The VTK pipeline behind SnapshotRenderer (private to vis/snapshot*.cpp): built once from the
// render settings and the lattice, then updated from each Frame (isosurfaces of the wrapped
// concentration, a slice, the solute points, the posed body surfaces, scalar bar and labels).
#include <vtkActor.h>
#include <vtkDataSetMapper.h>
#include <vtkExtractVOI.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkOutlineSource.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>

#include <array>
#include <vector>

#include "vis/offscreen.hpp"
#include "vis/snapshot.hpp"

namespace rwmi::vis {

struct SnapshotRenderer::Pipeline {
  Pipeline(const RenderSettings& settings, const GridGeometry& grid);
  // Updates every actor from `frame`, renders and returns the RGB image.
  vtkSmartPointer<vtkImageData> draw(const Frame& frame);

  const RenderSettings& settings;
  const GridGeometry grid;
  OffscreenWindow window;
  vtkNew<vtkRenderer> renderer;
  double bounds[6];
  std::array<double, 3> text_color;

  vtkNew<vtkImageData> concentration_image;
  vtkNew<vtkFlyingEdges3D> isosurface;
  vtkNew<vtkPolyDataMapper> iso_mapper;
  vtkNew<vtkActor> iso_actor;

  vtkNew<vtkImageData> speed_image;
  std::vector<float> speed;
  vtkNew<vtkExtractVOI> slice;
  vtkNew<vtkDataSetMapper> slice_mapper;
  vtkNew<vtkActor> slice_actor;

  vtkNew<vtkOutlineSource> outline;
  vtkNew<vtkPolyDataMapper> outline_mapper;
  vtkNew<vtkActor> outline_actor;

  vtkNew<vtkPolyData> points;
  vtkNew<vtkPolyDataMapper> points_mapper;
  vtkNew<vtkActor> points_actor;
  vtkIdType vertex_count = -1;

  std::vector<vtkSmartPointer<vtkPolyDataMapper>> shape_mappers;
  std::vector<vtkSmartPointer<vtkActor>> body_actors;

  vtkNew<vtkScalarBarActor> scalar_bar;
  vtkNew<vtkTextActor> time_label;
  vtkNew<vtkTextActor> bar_title;  // left of the horizontal scalar bar (VTK's title overlaps)

 private:
  // Built once.
  void build_renderer();
  void build_isosurface();
  void build_slice_and_outline();
  void build_points();
  void build_scalar_bar();
  void build_time_label();
  // Per frame; each returns the colour table it drew with (null when it drew nothing).
  vtkSmartPointer<vtkLookupTable> show_isosurfaces(const Frame& frame, double& c_max);
  vtkSmartPointer<vtkLookupTable> show_slice(const Frame& frame, double c_max);
  void show_scalar_bar(vtkLookupTable* table, bool velocity_title);
  void show_solute(const PointsView& solute);
  void set_vertex_cells(vtkIdType count);
  void show_bodies(const std::vector<Pose>& poses);
  void show_time_label(const Frame& frame);
};

}  // namespace rwmi::vis
