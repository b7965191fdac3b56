#include "vis/snapshot.hpp"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkDataSetMapper.h>
#include <vtkDoubleArray.h>
#include <vtkExtractVOI.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkOutlineSource.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "solver/common/parallel.hpp"
#include "solver/common/timer.hpp"
#include "vis/colormap.hpp"
#include "vis/offscreen.hpp"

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

vtkSmartPointer<vtkPolyData> with_normals(vtkPolyData* surface) {
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(surface);
  normals->SplittingOff();
  normals->ConsistencyOn();
  normals->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(normals->GetOutput());
  return out;
}

}  // namespace

std::string snapshot_file_name(long step) {
  char name[64];
  std::snprintf(name, sizeof name, "frame_%08ld.png", step);
  return name;
}

// The VTK objects, built once and updated per frame.
struct SnapshotRenderer::Pipeline {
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

  Pipeline(int w, int h) : window(w, h) {}
};

SnapshotRenderer::SnapshotRenderer(RenderSettings settings, GridGeometry grid,
                                   std::string output_dir)
    : settings_(std::move(settings)),
      grid_(grid),
      output_dir_(std::move(output_dir)),
      pipeline_(std::make_unique<Pipeline>(settings_.width, settings_.height)) {
  if (grid_.cells[0] < 2 || grid_.cells[1] < 2 || grid_.cells[2] < 2 || !(grid_.dx > 0))
    throw std::invalid_argument("SnapshotRenderer: grid needs >= 2 nodes per axis and dx > 0");
  Pipeline& p = *pipeline_;
  const Vec3 lo = grid_.lo, hi = grid_.hi();
  const double b[6] = {lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z()};
  std::copy(b, b + 6, p.bounds);
  p.text_color = text_color_for(settings_.background);

  p.window.window()->AddRenderer(p.renderer);
  p.window.window()->SetAlphaBitPlanes(1);
  p.renderer->SetBackground(settings_.background.data());
  // Depth peeling sorts the translucent nested isosurfaces correctly.
  p.renderer->SetUseDepthPeeling(1);
  // 4 peels and a 5% occlusion stop: nested shells stay sorted where it is visible, at about
  // half the cost of exact peeling on llvmpipe.
  p.renderer->SetMaximumNumberOfPeels(4);
  p.renderer->SetOcclusionRatio(0.05);

  // Node grid: origin lo + dx/2, spacing dx (cell-centred nodes).
  for (vtkImageData* image : {p.concentration_image.Get(), p.speed_image.Get()}) {
    image->SetDimensions(grid_.cells.data());
    image->SetOrigin(lo.x() + 0.5 * grid_.dx, lo.y() + 0.5 * grid_.dx, lo.z() + 0.5 * grid_.dx);
    image->SetSpacing(grid_.dx, grid_.dx, grid_.dx);
  }

  p.isosurface->SetInputData(p.concentration_image);
  p.isosurface->ComputeNormalsOn();
  p.isosurface->ComputeScalarsOn();  // scalar = level, coloured by the colour map
  p.iso_mapper->SetInputConnection(p.isosurface->GetOutputPort());
  p.iso_mapper->ScalarVisibilityOn();
  p.iso_mapper->UseLookupTableScalarRangeOn();
  p.iso_actor->SetMapper(p.iso_mapper);
  p.iso_actor->GetProperty()->SetOpacity(settings_.isosurface.opacity);
  p.iso_actor->GetProperty()->SetSpecular(0.25);
  p.iso_actor->GetProperty()->SetSpecularPower(30);
  p.renderer->AddActor(p.iso_actor);

  p.slice_mapper->SetInputConnection(p.slice->GetOutputPort());
  p.slice_mapper->ScalarVisibilityOn();
  p.slice_mapper->UseLookupTableScalarRangeOn();
  p.slice_actor->SetMapper(p.slice_mapper);
  p.slice_actor->GetProperty()->LightingOff();
  p.renderer->AddActor(p.slice_actor);

  p.outline->SetBounds(p.bounds);
  p.outline_mapper->SetInputConnection(p.outline->GetOutputPort());
  p.outline_actor->SetMapper(p.outline_mapper);
  p.outline_actor->GetProperty()->SetColor(p.text_color.data());
  p.outline_actor->GetProperty()->LightingOff();
  p.outline_actor->SetVisibility(settings_.outline);
  p.renderer->AddActor(p.outline_actor);

  p.points_mapper->SetInputData(p.points);
  p.points_mapper->ScalarVisibilityOff();
  p.points_actor->SetMapper(p.points_mapper);
  p.points_actor->GetProperty()->SetColor(settings_.point_color.data());
  p.points_actor->GetProperty()->SetPointSize(float(settings_.point_size));
  p.points_actor->GetProperty()->LightingOff();
  p.renderer->AddActor(p.points_actor);

  p.scalar_bar->SetTitle("");
  p.bar_title->GetTextProperty()->SetColor(p.text_color.data());
  p.bar_title->GetTextProperty()->SetFontSize(std::max(10, settings_.height / 40));
  p.bar_title->GetTextProperty()->SetJustificationToRight();
  p.bar_title->GetTextProperty()->SetVerticalJustificationToCentered();
  p.bar_title->SetDisplayPosition(int(0.19 * settings_.width), int(0.055 * settings_.height));
  p.renderer->AddActor2D(p.bar_title);
  p.scalar_bar->SetNumberOfLabels(4);
  p.scalar_bar->SetLabelFormat("%.3g");
  p.scalar_bar->SetOrientationToHorizontal();
  p.scalar_bar->SetPosition(0.2, 0.01);
  p.scalar_bar->SetWidth(0.6);
  p.scalar_bar->SetHeight(0.17);
  p.scalar_bar->SetBarRatio(0.2);
  p.scalar_bar->SetTextPad(2);
  p.scalar_bar->UnconstrainedFontSizeOn();
  for (vtkTextProperty* t :
       {p.scalar_bar->GetTitleTextProperty(), p.scalar_bar->GetLabelTextProperty()}) {
    t->SetColor(p.text_color.data());
    t->SetFontSize(std::max(10, settings_.height / 45));
    t->ShadowOff();
    t->BoldOff();
    t->ItalicOff();
  }
  p.renderer->AddActor2D(p.scalar_bar);

  p.time_label->GetTextProperty()->SetColor(p.text_color.data());
  p.time_label->GetTextProperty()->SetFontSize(std::max(12, settings_.height / 30));
  p.time_label->SetDisplayPosition(12, settings_.height - 12 - std::max(12, settings_.height / 30));
  p.renderer->AddActor2D(p.time_label);

  place_camera(p.renderer, settings_.camera, p.bounds);
}

SnapshotRenderer::~SnapshotRenderer() = default;

int SnapshotRenderer::add_shape(vtkSmartPointer<vtkPolyData> body_surface) {
  if (!body_surface) throw std::invalid_argument("add_shape: null surface");
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  if (!body_surface->GetPointData()->GetNormals()) body_surface = with_normals(body_surface);
  mapper->SetInputData(body_surface);
  mapper->ScalarVisibilityOff();
  pipeline_->shape_mappers.push_back(mapper);
  return int(pipeline_->shape_mappers.size()) - 1;
}

int SnapshotRenderer::add_shape(const std::vector<Vec3>& vertices,
                                const std::vector<std::array<int, 3>>& triangles) {
  auto surface = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetNumberOfPoints(vtkIdType(vertices.size()));
  for (std::size_t i = 0; i < vertices.size(); ++i)
    points->SetPoint(vtkIdType(i), vertices[i].data());
  vtkNew<vtkCellArray> cells;
  for (const auto& t : triangles) {
    for (int v : t)
      if (v < 0 || std::size_t(v) >= vertices.size())
        throw std::invalid_argument("add_shape: triangle index out of range");
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    cells->InsertNextCell(3, ids);
  }
  surface->SetPoints(points);
  surface->SetPolys(cells);
  return add_shape(with_normals(surface));
}

int SnapshotRenderer::add_body(int shape) {
  Pipeline& p = *pipeline_;
  if (shape < 0 || std::size_t(shape) >= p.shape_mappers.size())
    throw std::invalid_argument("add_body: unknown shape id");
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(p.shape_mappers[shape]);
  vtkProperty* property = actor->GetProperty();
  property->SetColor(settings_.particle_color.data());
  if (settings_.particle_style == ParticleStyle::kWireframe) {
    property->SetRepresentationToWireframe();
    property->LightingOff();
  } else {
    property->SetSpecular(0.3);
    property->SetSpecularPower(20);
  }
  actor->SetVisibility(settings_.particles);
  p.renderer->AddActor(actor);
  p.body_actors.push_back(actor);
  return int(p.body_actors.size()) - 1;
}

const void* SnapshotRenderer::wrapped_concentration() const {
  vtkDataArray* a = pipeline_->concentration_image->GetPointData()->GetScalars();
  return a ? a->GetVoidPointer(0) : nullptr;
}

std::string SnapshotRenderer::snapshot_dir() const {
  return (std::filesystem::path(output_dir_) / "snapshots").string();
}

vtkSmartPointer<vtkImageData> SnapshotRenderer::render(const Frame& frame) {
  Stopwatch clock;
  Pipeline& p = *pipeline_;
  const std::size_t n = grid_.node_count();
  const auto& iso = settings_.isosurface;

  // Concentration: wrap the solver's array (no copy), levels from the frame's maximum.
  double c_max = 0.0;
  vtkSmartPointer<vtkLookupTable> c_table;
  const bool has_c = !frame.concentration.empty();
  if (has_c) {
    p.concentration_image->GetPointData()->SetScalars(
        wrap(frame.concentration, n, "concentration"));
    p.concentration_image->Modified();
    c_max = field_max(frame.concentration, n);
    // The isosurface colours span [0, highest level] so that every level is distinct.
    double top_level = *std::max_element(iso.levels.begin(), iso.levels.end());
    if (iso.relative) top_level *= c_max;
    c_table = make_lookup_table(iso.colormap, 0.0, top_level > 0 ? top_level : 1.0);
  }
  const bool draw_iso = has_c && iso.enabled && c_max > 0.0;
  p.iso_actor->SetVisibility(draw_iso);
  if (draw_iso) {
    p.isosurface->SetNumberOfContours(int(iso.levels.size()));
    for (std::size_t i = 0; i < iso.levels.size(); ++i)
      p.isosurface->SetValue(int(i), iso.relative ? iso.levels[i] * c_max : iso.levels[i]);
    p.iso_mapper->SetLookupTable(c_table);
  }

  // Slice of concentration or velocity magnitude.
  vtkSmartPointer<vtkLookupTable> slice_table;
  const SliceSettings& s = settings_.slice;
  bool draw_slice = false;
  if (s.field == SliceField::kConcentration && has_c) {
    p.slice->SetInputData(p.concentration_image);
    slice_table = make_lookup_table(s.colormap, 0.0, c_max > 0 ? c_max : 1.0);
    draw_slice = true;
  } else if (s.field == SliceField::kVelocityMagnitude && !frame.velocity[0].empty() &&
             !frame.velocity[1].empty() && !frame.velocity[2].empty()) {
    p.speed.resize(n);
    const auto& u = frame.velocity;
    for_each_cell(index_t(n), [&](index_t i) {
      p.speed[i] = float(std::sqrt(u[0][i] * u[0][i] + u[1][i] * u[1][i] + u[2][i] * u[2][i]));
    });
    p.speed_image->GetPointData()->SetScalars(wrap(FieldView(p.speed), n, "velocity_magnitude"));
    p.speed_image->Modified();
    const double u_max = field_max(FieldView(p.speed), n);
    slice_table = make_lookup_table(s.colormap, 0.0, u_max > 0 ? u_max : 1.0);
    p.slice->SetInputData(p.speed_image);
    draw_slice = true;
  }
  p.slice_actor->SetVisibility(draw_slice);
  if (draw_slice) {
    int voi[6] = {0, grid_.cells[0] - 1, 0, grid_.cells[1] - 1, 0, grid_.cells[2] - 1};
    const int cells = grid_.cells[s.axis];
    const int index = std::clamp(int(std::lround(s.position * cells - 0.5)), 0, cells - 1);
    voi[2 * s.axis] = voi[2 * s.axis + 1] = index;
    p.slice->SetVOI(voi);
    p.slice_mapper->SetLookupTable(slice_table);
  }

  // Scalar bar: the isosurface colour map, else the slice's.
  vtkLookupTable* bar_table = draw_iso ? c_table.Get() : draw_slice ? slice_table.Get() : nullptr;
  p.scalar_bar->SetVisibility(settings_.scalar_bar && bar_table != nullptr);
  p.bar_title->SetVisibility(settings_.scalar_bar && bar_table != nullptr);
  if (bar_table) {
    p.scalar_bar->SetLookupTable(bar_table);
    p.bar_title->SetInput(!draw_iso && s.field == SliceField::kVelocityMagnitude ? "|u| [m/s]"
                                                                                 : "concentration");
  }

  // Solute particles: a subsample of at most settings_.solute_points (a copy, necessarily:
  // VTK points are interleaved, the solver's are SoA).
  const PointsView& sp = frame.solute;
  const bool draw_points = settings_.solute_points > 0 && sp.count > 0 && sp.x && sp.y && sp.z;
  p.points_actor->SetVisibility(draw_points);
  if (draw_points) {
    const std::size_t stride = (sp.count + std::size_t(settings_.solute_points) - 1) /
                               std::size_t(settings_.solute_points);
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
    p.points->SetPoints(pts);
    if (m != p.vertex_count) {  // one vertex cell per point
      vtkNew<vtkIdTypeArray> offsets, connectivity;
      offsets->SetNumberOfValues(m + 1);
      connectivity->SetNumberOfValues(m);
      for (vtkIdType i = 0; i <= m; ++i) offsets->SetValue(i, i);
      for (vtkIdType i = 0; i < m; ++i) connectivity->SetValue(i, i);
      vtkNew<vtkCellArray> verts;
      verts->SetData(offsets, connectivity);
      p.points->SetVerts(verts);
      p.vertex_count = m;
    }
    p.points->Modified();
  }

  // Particle surfaces: the body-frame mesh posed by a 4x4 matrix (no mesh copy).
  if (frame.body_poses.size() != p.body_actors.size() && !(frame.body_poses.empty()))
    throw std::invalid_argument(
        "SnapshotRenderer::render: " + std::to_string(frame.body_poses.size()) + " poses for " +
        std::to_string(p.body_actors.size()) + " bodies");
  for (std::size_t b = 0; b < p.body_actors.size(); ++b) {
    const bool posed = b < frame.body_poses.size();
    p.body_actors[b]->SetVisibility(settings_.particles && posed);
    if (!posed) continue;
    const Pose& pose = frame.body_poses[b];
    const Mat3 r = pose.orientation.normalized().toRotationMatrix();
    vtkNew<vtkMatrix4x4> m;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) m->SetElement(i, j, r(i, j));
      m->SetElement(i, 3, pose.position[i]);
    }
    p.body_actors[b]->SetUserMatrix(m);
  }

  p.time_label->SetVisibility(settings_.time_label);
  if (settings_.time_label) {
    char text[96];
    std::snprintf(text, sizeof text, "t = %.4g s   (step %ld)", frame.time, frame.step);
    p.time_label->SetInput(text);
  }

  place_camera(p.renderer, settings_.camera, p.bounds);
  auto image = p.window.render_rgb();
  render_seconds_ += clock.seconds();
  ++frames_;
  return image;
}

std::string SnapshotRenderer::write(const Frame& frame) {
  namespace fs = std::filesystem;
  const fs::path dir = snapshot_dir();
  const std::string path = (dir / snapshot_file_name(frame.step)).string();
  write_png(render(frame), path);
  written_.erase(std::remove_if(written_.begin(), written_.end(),
                                [&](const auto& e) { return e.first == frame.step; }),
                 written_.end());
  written_.emplace_back(frame.step, frame.time);
  const fs::path index = dir / "frames.csv";
  const fs::path temporary = dir / "frames.csv.tmp";
  {
    std::ofstream out(temporary);
    out << "step,time,file\n";
    char time[40];
    for (const auto& [step, t] : written_) {
      std::snprintf(time, sizeof time, "%.17g", t);
      out << step << ',' << time << ',' << snapshot_file_name(step) << '\n';
    }
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  }
  fs::rename(temporary, index);
  return path;
}

}  // namespace rwmi::vis
