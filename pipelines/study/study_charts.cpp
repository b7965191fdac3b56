#include "pipelines/study/study_charts.hpp"

#include <vtkActor2D.h>
#include <vtkImageData.h>
#include <vtkImageMapper.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "vis/chart.hpp"
#include "vis/colormap.hpp"
#include "vis/offscreen.hpp"

namespace rwmi::study {

void write_sigma_chart(const std::filesystem::path& png, const std::string& shape,
                       const DispersionAnalysis& a, double radius) {
  const bool slip = a.slip.eq39 > 0.0;
  vis::ChartSpec spec;
  spec.title = "sigma^2/(2R)^2 of the z-profile, " + shape;
  spec.x_label = slip ? "U_slip t / (2R)" : "t [s] (no slip velocity)";
  spec.y_label = "sigma^2 / (2R)^2";
  vis::Series data, line;
  data.name = "Gaussian fits (" + std::to_string(a.realizations) + " realizations)";
  data.style = vis::SeriesStyle::kPoints;
  data.marker_size = 6.0;
  data.color = std::array<double, 3>{0.122, 0.467, 0.706};
  for (std::size_t i = 0; i < a.sigma.size(); ++i) {
    data.x.push_back(slip ? a.dimensionless_time[i] : a.sigma[i].time);
    data.y.push_back(a.sigma2_over_4r2[i]);
  }
  char label[128];
  std::snprintf(label, sizeof label, "Eq. 38 fit: K = %.4g, offset = %.3g", a.K, a.offset);
  line.name = label;
  line.color = std::array<double, 3>{0.839, 0.153, 0.157};
  line.line_width = 1.5;
  for (std::size_t i : {a.range.fit.first, a.range.fit.last}) {
    const double t = a.sigma[i].time;
    line.x.push_back(slip ? a.dimensionless_time[i] : t);
    line.y.push_back((a.range.fit.offset + a.range.fit.slope * t) / (4.0 * radius * radius));
  }
  spec.series = {line, data};  // the points drawn over the line
  vis::render_line_chart(spec, png.string());
}

namespace {

struct HeatmapLayout {
  int width = 860, height = 760;
  int left = 200, top = 70, bottom = 170, bar = 110;
  int cell = 0;
  std::size_t rows = 0, columns = 0;
  HeatmapRange range;
  int x0() const { return left; }
  int y_top() const { return height - top; }  // VTK images grow upwards
};

using Rgb = std::array<double, 3>;

void fill_rect(vtkImageData* image, int x0, int y0, int x1, int y1, const Rgb& c) {
  auto* p = static_cast<unsigned char*>(image->GetScalarPointer());
  int dims[3];
  image->GetDimensions(dims);
  for (int y = std::max(y0, 0); y < std::min(y1, dims[1]); ++y)
    for (int x = std::max(x0, 0); x < std::min(x1, dims[0]); ++x)
      for (int k = 0; k < 3; ++k)
        p[3 * (std::size_t(y) * dims[0] + x) + k] = static_cast<unsigned char>(255.0 * c[k] + 0.5);
}

// v's place in the range, 0 (low) to 1 (high).
double range_fraction(double v, const HeatmapRange& r) {
  return std::clamp((v - r.low) / (r.high - r.low), 0.0, 1.0);
}

Rgb cell_colour(double v, const HeatmapRange& r) {
  if (!std::isfinite(v)) return {0.75, 0.75, 0.75};
  return vis::colormap_color(Colormap::kCoolWarm, range_fraction(v, r));
}

vtkSmartPointer<vtkImageData> heatmap_pixels(const HeatmapLayout& l,
                                             const std::vector<std::vector<double>>& m) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(l.width, l.height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  fill_rect(image, 0, 0, l.width, l.height, {1, 1, 1});
  for (std::size_t i = 0; i < l.rows; ++i)
    for (std::size_t j = 0; j < l.columns; ++j) {
      const int x = l.x0() + int(j) * l.cell, y = l.y_top() - int(i + 1) * l.cell;
      fill_rect(image, x + 1, y + 1, x + l.cell - 1, y + l.cell - 1, cell_colour(m[i][j], l.range));
    }
  const int bx = l.x0() + int(l.columns) * l.cell + 30, span = int(l.rows) * l.cell;
  for (int y = 0; y < span; ++y)  // colour bar from range.low (bottom) to range.high (top)
    fill_rect(image, bx, l.y_top() - span + y, bx + 24, l.y_top() - span + y + 1,
              cell_colour(l.range.low + (l.range.high - l.range.low) * (y + 0.5) / span, l.range));
  return image;
}

void add_text(vtkRenderer* r, std::vector<vtkSmartPointer<vtkTextActor>>& keep,
              const std::string& text, int x, int y, int size, int justify, double angle = 0.0,
              const Rgb& colour = {0, 0, 0}) {
  auto t = vtkSmartPointer<vtkTextActor>::New();
  t->SetInput(text.c_str());
  auto* p = t->GetTextProperty();
  p->SetFontSize(size);
  p->SetColor(colour[0], colour[1], colour[2]);
  p->SetJustification(justify);
  p->SetVerticalJustificationToCentered();
  p->SetOrientation(angle);
  t->SetDisplayPosition(x, y);
  r->AddActor2D(t);
  keep.push_back(t);
}

void add_labels(vtkRenderer* r, std::vector<vtkSmartPointer<vtkTextActor>>& keep,
                const HeatmapLayout& l, const std::string& title,
                const std::vector<std::string>& row_labels,
                const std::vector<std::string>& column_labels,
                const std::vector<std::vector<double>>& m) {
  add_text(r, keep, title, l.width / 2, l.height - l.top / 2, 22, VTK_TEXT_CENTERED);
  for (std::size_t j = 0; j < l.columns; ++j) {
    const int xc = l.x0() + int(j) * l.cell + l.cell / 2;
    add_text(r, keep, column_labels[j], xc + 6, l.y_top() - int(l.rows) * l.cell - 12, 17,
             VTK_TEXT_RIGHT, 45.0);
  }
  for (std::size_t i = 0; i < l.rows; ++i) {
    const int yc = l.y_top() - int(i) * l.cell - l.cell / 2;
    add_text(r, keep, row_labels[i], l.x0() - 10, yc, 17, VTK_TEXT_RIGHT);
    for (std::size_t j = 0; j < l.columns; ++j) {
      char value[32];
      std::snprintf(value, sizeof value, std::isfinite(m[i][j]) ? l.range.format : "n/a", m[i][j]);
      const bool dark =
          std::isfinite(m[i][j]) && std::abs(2.0 * range_fraction(m[i][j], l.range) - 1.0) > 0.6;
      add_text(r, keep, value, l.x0() + int(j) * l.cell + l.cell / 2, yc, 16, VTK_TEXT_CENTERED,
               0.0, dark ? Rgb{1, 1, 1} : Rgb{0, 0, 0});
    }
  }
  const int bx = l.x0() + int(l.columns) * l.cell + 30, span = int(l.rows) * l.cell;
  for (int k = 0; k <= 4; ++k) {
    const double v = l.range.low + 0.25 * k * (l.range.high - l.range.low);
    char tick[32];
    std::snprintf(tick, sizeof tick, l.range.tick_format, v);
    add_text(r, keep, tick, bx + 30, l.y_top() - span + int(0.25 * k * span), 15, VTK_TEXT_LEFT);
  }
}

}  // namespace

void write_heatmap(const std::filesystem::path& png, const std::string& title,
                   const std::vector<std::string>& labels,
                   const std::vector<std::vector<double>>& matrix) {
  write_heatmap(png, title, labels, labels, matrix, HeatmapRange{});
}

void write_heatmap(const std::filesystem::path& png, const std::string& title,
                   const std::vector<std::string>& row_labels,
                   const std::vector<std::string>& column_labels,
                   const std::vector<std::vector<double>>& matrix, const HeatmapRange& range) {
  HeatmapLayout l;
  l.rows = row_labels.size();
  l.columns = column_labels.size();
  l.range = range;
  if (l.rows == 0 || l.columns == 0) return;
  l.cell = std::min((l.width - l.left - l.bar) / int(l.columns),
                    (l.height - l.top - l.bottom) / int(l.rows));
  vis::OffscreenWindow window(l.width, l.height);
  // Two render-window layers: the cells (0) and, drawn over them, the text (1).
  vtkNew<vtkRenderer> renderer, text;
  renderer->SetBackground(1, 1, 1);
  window.window()->SetNumberOfLayers(2);
  text->SetLayer(1);
  window.window()->AddRenderer(renderer);
  window.window()->AddRenderer(text);
  vtkNew<vtkImageMapper> mapper;
  mapper->SetInputData(heatmap_pixels(l, matrix));
  mapper->SetColorWindow(255);
  mapper->SetColorLevel(127.5);
  vtkNew<vtkActor2D> pixels;
  pixels->SetMapper(mapper);
  renderer->AddActor2D(pixels);
  std::vector<vtkSmartPointer<vtkTextActor>> keep;
  add_labels(text, keep, l, title, row_labels, column_labels, matrix);
  vis::write_png(window.render_rgb(), png.string());
}

}  // namespace rwmi::study
