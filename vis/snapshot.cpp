#include "vis/snapshot.hpp"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "solver/common/error.hpp"
#include "solver/common/temporary_name.hpp"
#include "solver/common/timer.hpp"
#include "vis/offscreen.hpp"
#include "vis/snapshot_pipeline.hpp"

namespace rwmi::vis {
namespace {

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

SnapshotRenderer::SnapshotRenderer(RenderSettings settings, GridGeometry grid,
                                   std::string output_dir)
    : settings_(std::move(settings)), grid_(grid), output_dir_(std::move(output_dir)) {
  if (grid_.cells[0] < 2 || grid_.cells[1] < 2 || grid_.cells[2] < 2 || !(grid_.dx > 0))
    throw std::invalid_argument("SnapshotRenderer: grid needs >= 2 nodes per axis and dx > 0");
  pipeline_ = std::make_unique<Pipeline>(settings_, grid_);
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
  actor->SetVisibility(settings_.bodies);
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
  auto image = pipeline_->draw(frame);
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
  write_index();
  return path;
}

void SnapshotRenderer::restore_written(std::vector<std::pair<long, double>> written) {
  written_ = std::move(written);
  if (!written_.empty()) write_index();
}

void SnapshotRenderer::write_index() const {
  namespace fs = std::filesystem;
  const fs::path dir = snapshot_dir();
  fs::create_directories(dir);
  const fs::path index = dir / "frames.csv";
  const fs::path temporary = rwmi::unique_temporary_path(index);
  {
    std::ofstream out(temporary);
    out << "step,time,file\n";
    char time[40];
    for (const auto& [step, t] : written_) {
      std::snprintf(time, sizeof time, "%.17g", t);
      out << step << ',' << time << ',' << snapshot_file_name(step) << '\n';
    }
    out.flush();
    if (!out) {
      out.close();
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw rwmi::OutputError(index.string(), "the frame list could not be written",
                              rwmi::diagnose_write_failure(dir, errno));
    }
  }
  fs::rename(temporary, index);
}

}  // namespace rwmi::vis
