#include "vis/snapshot_pipeline.hpp"

#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "solver/common/parallel.hpp"
#include "vis/colormap.hpp"

namespace rwmi::vis {
namespace {

// Wraps a solver array in a VTK array without copying (save = 1: VTK never frees it). The
// filters used here only read their input, so the const_cast is never written through.
vtkSmartPointer<vtkDataArray> wrap(const FieldView& field, std::size_t n, const char* name) {
  vtkSmartPointer<vtkDataArray> array;
  if (field.d) {
    auto a = vtkSmartPointer<vtkDoubleArray>::New();
    a->SetArray(const_cast<double*>(field.d), vtkIdType(n), 1);
    array = a;
  } else {
    auto a = vtkSmartPointer<vtkFloatArray>::New();
    a->SetArray(const_cast<float*>(field.f), vtkIdType(n), 1);
    array = a;
  }
  array->SetName(name);
  return array;
}

double field_max(const FieldView& field, std::size_t n) {
  double m = 0.0;
  if (field.d)
    for (std::size_t i = 0; i < n; ++i) m = std::max(m, field.d[i]);
  else
    for (std::size_t i = 0; i < n; ++i) m = std::max(m, double(field.f[i]));
  return m;
}

std::array<double, 3> text_color_for(const std::array<double, 3>& background) {
  const double luminance = 0.2126 * background[0] + 0.7152 * background[1] + 0.0722 * background[2];
  return luminance > 0.5 ? std::array<double, 3>{0, 0, 0} : std::array<double, 3>{1, 1, 1};
}

void place_camera(vtkRenderer* renderer, const CameraSettings& c, const double bounds[6]) {
  vtkCamera* camera = renderer->GetActiveCamera();
  if (c.preset == CameraPreset::kExplicit) {
    camera->SetPosition(c.position.data());
    camera->SetFocalPoint(c.focal_point.data());
    camera->SetViewUp(c.view_up.data());
    camera->SetViewAngle(30.0);
  } else {
    // Direction from the focal point to the camera and the view-up, per preset.
    double d[3] = {1, -1, 1}, up[3] = {0, 0, 1};
    if (c.preset == CameraPreset::kFront) d[0] = 0, d[1] = -1, d[2] = 0;
    if (c.preset == CameraPreset::kSide) d[0] = 1, d[1] = 0, d[2] = 0;
    if (c.preset == CameraPreset::kTop) d[0] = 0, d[1] = 0, d[2] = 1, up[1] = 1, up[2] = 0;
    const double centre[3] = {0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]),
                              0.5 * (bounds[4] + bounds[5])};
    camera->SetFocalPoint(centre);
    camera->SetPosition(centre[0] + d[0], centre[1] + d[1], centre[2] + d[2]);
    camera->SetViewUp(up);
    camera->SetViewAngle(30.0);
    renderer->ResetCamera(const_cast<double*>(bounds));
  }
  camera->Zoom(c.zoom);
  renderer->ResetCameraClippingRange(const_cast<double*>(bounds));
}

}  // namespace

SnapshotRenderer::Pipeline::Pipeline(const RenderSettings& s, const GridGeometry& g)
    : settings(s), grid(g), window(s.width, s.height) {
  const Vec3 lo = grid.lo, hi = grid.hi();
  const double b[6] = {lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z()};
  std::copy(b, b + 6, bounds);
  text_color = text_color_for(settings.background);
  build_renderer();
  build_isosurface();
  build_slice_and_outline();
  build_points();
  build_scalar_bar();
  build_time_label();
  place_camera(renderer, settings.camera, bounds);
}

void SnapshotRenderer::Pipeline::build_renderer() {
  window.window()->AddRenderer(renderer);
  window.window()->SetAlphaBitPlanes(1);
  renderer->SetBackground(settings.background.data());
  // Depth peeling sorts the translucent nested isosurfaces correctly.
  renderer->SetUseDepthPeeling(1);
  // 4 peels and a 5% occlusion stop: nested shells stay sorted where it is visible, at about
  // half the cost of exact peeling on llvmpipe.
  renderer->SetMaximumNumberOfPeels(4);
  renderer->SetOcclusionRatio(0.05);
  // Node grid: origin lo + dx/2, spacing dx (cell-centred nodes).
  for (vtkImageData* image : {concentration_image.Get(), speed_image.Get()}) {
    image->SetDimensions(grid.cells.data());
    image->SetOrigin(grid.lo.x() + 0.5 * grid.dx, grid.lo.y() + 0.5 * grid.dx,
                     grid.lo.z() + 0.5 * grid.dx);
    image->SetSpacing(grid.dx, grid.dx, grid.dx);
  }
}

void SnapshotRenderer::Pipeline::build_isosurface() {
  isosurface->SetInputData(concentration_image);
  isosurface->ComputeNormalsOn();
  isosurface->ComputeScalarsOn();  // scalar = level, coloured by the colour map
  iso_mapper->SetInputConnection(isosurface->GetOutputPort());
  iso_mapper->ScalarVisibilityOn();
  iso_mapper->UseLookupTableScalarRangeOn();
  iso_actor->SetMapper(iso_mapper);
  iso_actor->GetProperty()->SetOpacity(settings.isosurface.opacity);
  iso_actor->GetProperty()->SetSpecular(0.25);
  iso_actor->GetProperty()->SetSpecularPower(30);
  renderer->AddActor(iso_actor);
}

void SnapshotRenderer::Pipeline::build_slice_and_outline() {
  slice_mapper->SetInputConnection(slice->GetOutputPort());
  slice_mapper->ScalarVisibilityOn();
  slice_mapper->UseLookupTableScalarRangeOn();
  slice_actor->SetMapper(slice_mapper);
  slice_actor->GetProperty()->LightingOff();
  renderer->AddActor(slice_actor);

  outline->SetBounds(bounds);
  outline_mapper->SetInputConnection(outline->GetOutputPort());
  outline_actor->SetMapper(outline_mapper);
  outline_actor->GetProperty()->SetColor(text_color.data());
  outline_actor->GetProperty()->LightingOff();
  outline_actor->SetVisibility(settings.outline);
  renderer->AddActor(outline_actor);
}

void SnapshotRenderer::Pipeline::build_points() {
  points_mapper->SetInputData(points);
  points_mapper->ScalarVisibilityOff();
  points_actor->SetMapper(points_mapper);
  points_actor->GetProperty()->SetColor(settings.point_color[0], settings.point_color[1],
                                        settings.point_color[2]);
  points_actor->GetProperty()->SetPointSize(float(settings.point_size));
  points_actor->GetProperty()->LightingOff();
  renderer->AddActor(points_actor);
}

void SnapshotRenderer::Pipeline::build_scalar_bar() {
  scalar_bar->SetTitle("");
  bar_title->GetTextProperty()->SetColor(text_color.data());
  bar_title->GetTextProperty()->SetFontSize(std::max(10, settings.height / 40));
  bar_title->GetTextProperty()->SetJustificationToRight();
  bar_title->GetTextProperty()->SetVerticalJustificationToCentered();
  bar_title->SetDisplayPosition(int(0.19 * settings.width), int(0.055 * settings.height));
  renderer->AddActor2D(bar_title);
  scalar_bar->SetNumberOfLabels(4);
  scalar_bar->SetLabelFormat("%.3g");
  scalar_bar->SetOrientationToHorizontal();
  scalar_bar->SetPosition(0.2, 0.01);
  scalar_bar->SetWidth(0.6);
  scalar_bar->SetHeight(0.17);
  scalar_bar->SetBarRatio(0.2);
  scalar_bar->SetTextPad(2);
  scalar_bar->UnconstrainedFontSizeOn();
  for (vtkTextProperty* t :
       {scalar_bar->GetTitleTextProperty(), scalar_bar->GetLabelTextProperty()}) {
    t->SetColor(text_color.data());
    t->SetFontSize(std::max(10, settings.height / 45));
    t->ShadowOff();
    t->BoldOff();
    t->ItalicOff();
  }
  renderer->AddActor2D(scalar_bar);
}

void SnapshotRenderer::Pipeline::build_time_label() {
  time_label->GetTextProperty()->SetColor(text_color.data());
  time_label->GetTextProperty()->SetFontSize(std::max(12, settings.height / 30));
  time_label->SetDisplayPosition(12, settings.height - 12 - std::max(12, settings.height / 30));
  renderer->AddActor2D(time_label);
}

vtkSmartPointer<vtkImageData> SnapshotRenderer::Pipeline::draw(const Frame& frame) {
  double c_max = 0.0;
  const auto iso_table = show_isosurfaces(frame, c_max);
  const auto slice_table = show_slice(frame, c_max);
  // Scalar bar: the isosurface colour map, else the slice's.
  show_scalar_bar(iso_table ? iso_table.Get() : slice_table.Get(),
                  !iso_table && settings.slice.field == SliceField::kVelocityMagnitude);
  show_solute(frame.solute);
  show_bodies(frame.body_poses);
  show_time_label(frame);
  place_camera(renderer, settings.camera, bounds);
  return window.render_rgb();
}

// Concentration: wrap the solver's array (no copy), levels from the frame's maximum.
vtkSmartPointer<vtkLookupTable> SnapshotRenderer::Pipeline::show_isosurfaces(const Frame& frame,
                                                                             double& c_max) {
  const std::size_t n = grid.node_count();
  const auto& iso = settings.isosurface;
  vtkSmartPointer<vtkLookupTable> table;
  const bool has_c = !frame.concentration.empty();
  if (has_c) {
    concentration_image->GetPointData()->SetScalars(wrap(frame.concentration, n, "concentration"));
    concentration_image->Modified();
    c_max = field_max(frame.concentration, n);
    // The isosurface colours span [0, highest level] so that every level is distinct.
    double top_level = *std::max_element(iso.levels.begin(), iso.levels.end());
    if (iso.relative) top_level *= c_max;
    table = make_lookup_table(iso.colormap, 0.0, top_level > 0 ? top_level : 1.0);
  }
  const bool draw_iso = has_c && iso.enabled && c_max > 0.0;
  iso_actor->SetVisibility(draw_iso);
  if (!draw_iso) return nullptr;
  isosurface->SetNumberOfContours(int(iso.levels.size()));
  for (std::size_t i = 0; i < iso.levels.size(); ++i)
    isosurface->SetValue(int(i), iso.relative ? iso.levels[i] * c_max : iso.levels[i]);
  iso_mapper->SetLookupTable(table);
  return table;
}

// Slice of concentration or velocity magnitude.
vtkSmartPointer<vtkLookupTable> SnapshotRenderer::Pipeline::show_slice(const Frame& frame,
                                                                       double c_max) {
  const std::size_t n = grid.node_count();
  const SliceSettings& s = settings.slice;
  const auto& u = frame.velocity;
  vtkSmartPointer<vtkLookupTable> table;
  if (s.field == SliceField::kConcentration && !frame.concentration.empty()) {
    slice->SetInputData(concentration_image);
    table = make_lookup_table(s.colormap, 0.0, c_max > 0 ? c_max : 1.0);
  } else if (s.field == SliceField::kVelocityMagnitude && !u[0].empty() && !u[1].empty() &&
             !u[2].empty()) {
    speed.resize(n);
    for_each_cell(index_t(n), [&](index_t i) {
      speed[i] = float(std::sqrt(u[0][i] * u[0][i] + u[1][i] * u[1][i] + u[2][i] * u[2][i]));
    });
    speed_image->GetPointData()->SetScalars(wrap(FieldView(speed), n, "velocity_magnitude"));
    speed_image->Modified();
    const double u_max = field_max(FieldView(speed), n);
    table = make_lookup_table(s.colormap, 0.0, u_max > 0 ? u_max : 1.0);
    slice->SetInputData(speed_image);
  }
  slice_actor->SetVisibility(table != nullptr);
  if (!table) return nullptr;
  int voi[6] = {0, grid.cells[0] - 1, 0, grid.cells[1] - 1, 0, grid.cells[2] - 1};
  const int cells = grid.cells[s.axis];
  const int index = std::clamp(int(std::lround(s.position * cells - 0.5)), 0, cells - 1);
  voi[2 * s.axis] = voi[2 * s.axis + 1] = index;
  slice->SetVOI(voi);
  slice_mapper->SetLookupTable(table);
  return table;
}

void SnapshotRenderer::Pipeline::show_scalar_bar(vtkLookupTable* table, bool velocity_title) {
  const bool visible = settings.scalar_bar && table != nullptr;
  scalar_bar->SetVisibility(visible);
  bar_title->SetVisibility(visible);
  if (!table) return;
  scalar_bar->SetLookupTable(table);
  bar_title->SetInput(velocity_title ? "|u| [m/s]" : "concentration");
}

// Solute particles: a subsample of at most settings.solute_points (a copy, necessarily: VTK
// points are interleaved, the solver's are SoA).
void SnapshotRenderer::Pipeline::show_solute(const PointsView& sp) {
  const bool draw_points = settings.solute_points > 0 && sp.count > 0 && sp.x && sp.y && sp.z;
  points_actor->SetVisibility(draw_points);
  if (!draw_points) return;
  const std::size_t stride =
      (sp.count + std::size_t(settings.solute_points) - 1) / std::size_t(settings.solute_points);
  const vtkIdType m = vtkIdType((sp.count + stride - 1) / stride);
  vtkNew<vtkFloatArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(m);
  float* out = xyz->GetPointer(0);
  for_each_particle(m, [&](index_t i) {
    const std::size_t src = std::size_t(i) * stride;
    out[3 * i] = float(sp.x[src]);
    out[3 * i + 1] = float(sp.y[src]);
    out[3 * i + 2] = float(sp.z[src]);
  });
  vtkNew<vtkPoints> pts;
  pts->SetData(xyz);
  points->SetPoints(pts);
  if (m != vertex_count) set_vertex_cells(m);
  points->Modified();
}

// One vertex cell per point.
void SnapshotRenderer::Pipeline::set_vertex_cells(vtkIdType count) {
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(count + 1);
  connectivity->SetNumberOfValues(count);
  for (vtkIdType i = 0; i <= count; ++i) offsets->SetValue(i, i);
  for (vtkIdType i = 0; i < count; ++i) connectivity->SetValue(i, i);
  vtkNew<vtkCellArray> verts;
  verts->SetData(offsets, connectivity);
  points->SetVerts(verts);
  vertex_count = count;
}

// Body surfaces: the body-frame mesh posed by a 4x4 matrix (no mesh copy).
void SnapshotRenderer::Pipeline::show_bodies(const std::vector<Pose>& poses) {
  if (poses.size() != body_actors.size() && !poses.empty())
    throw std::invalid_argument("SnapshotRenderer::render: " + std::to_string(poses.size()) +
                                " poses for " + std::to_string(body_actors.size()) + " bodies");
  for (std::size_t b = 0; b < body_actors.size(); ++b) {
    const bool posed = b < poses.size();
    body_actors[b]->SetVisibility(settings.bodies && posed);
    if (!posed) continue;
    const Pose& pose = poses[b];
    const Mat3 r = pose.orientation.normalized().toRotationMatrix();
    vtkNew<vtkMatrix4x4> m;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) m->SetElement(i, j, r(i, j));
      m->SetElement(i, 3, pose.position[i]);
    }
    body_actors[b]->SetUserMatrix(m);
  }
}

void SnapshotRenderer::Pipeline::show_time_label(const Frame& frame) {
  time_label->SetVisibility(settings.time_label);
  if (!settings.time_label) return;
  char text[96];
  std::snprintf(text, sizeof text, "t = %.4g s   (step %ld)", frame.time, frame.step);
  time_label->SetInput(text);
}

}  // namespace rwmi::vis
