#pragma once
// Off-screen line charts (VTK charts: vtkChartXY in a vtkContextView drawn into an OSMesa
// window): several series, axis titles, a legend, optional log axes. Reusable for the
// random-walk validation profiles (paper Figs. 5-6), sigma^2(t), boundary heights and
// run-time-versus-error plots.
#include <vtkSmartPointer.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

class vtkImageData;

namespace rwmi::vis {

enum class SeriesStyle { kLine, kPoints, kLinePoints };

struct Series {
  std::string name;  // legend entry
  std::vector<double> x, y;
  SeriesStyle style = SeriesStyle::kLine;
  std::optional<std::array<double, 3>> color;  // RGB in [0, 1]; default: the palette
  double line_width = 2.0;                     // pixels
  double marker_size = 7.0;                    // pixels
};

struct ChartSpec {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  int width = 800, height = 600;
  bool log_x = false, log_y = false;
  bool legend = true;
  // Fixed axis ranges; unset: fitted to the data.
  std::optional<std::array<double, 2>> x_range, y_range;
};

// The i-th colour of the default palette (Tableau 10).
std::array<double, 3> palette_color(std::size_t i);

// Renders the chart and returns the RGB image; throws std::invalid_argument for a series
// with x/y of different lengths or no series at all.
vtkSmartPointer<vtkImageData> render_line_chart_image(const ChartSpec& spec);
// Renders the chart into a PNG (temporary name + rename).
void render_line_chart(const ChartSpec& spec, const std::string& path);

}  // namespace rwmi::vis
