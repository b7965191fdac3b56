#include "vis/chart.hpp"

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <stdexcept>

#include "vis/offscreen.hpp"

namespace rwmi::vis {

std::array<double, 3> palette_color(std::size_t i) {
  static const std::array<double, 3> tableau[10] = {
      {0.122, 0.467, 0.706}, {1.000, 0.498, 0.055}, {0.173, 0.627, 0.173}, {0.839, 0.153, 0.157},
      {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294}, {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498},
      {0.737, 0.741, 0.133}, {0.090, 0.745, 0.812}};
  return tableau[i % 10];
}

namespace {

vtkSmartPointer<vtkTable> series_table(const Series& s) {
  auto table = vtkSmartPointer<vtkTable>::New();
  vtkNew<vtkDoubleArray> x, y;
  x->SetName("x");
  y->SetName(s.name.empty() ? "y" : s.name.c_str());
  x->SetNumberOfValues(vtkIdType(s.x.size()));
  y->SetNumberOfValues(vtkIdType(s.y.size()));
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    x->SetValue(vtkIdType(i), s.x[i]);
    y->SetValue(vtkIdType(i), s.y[i]);
  }
  table->AddColumn(x);
  table->AddColumn(y);
  return table;
}

void style_axis(vtkAxis* axis, const std::string& title, bool log, int font,
                const std::optional<std::array<double, 2>>& range) {
  axis->SetTitle(title);
  axis->SetLogScale(log);
  axis->GetTitleProperties()->SetFontSize(font);
  axis->GetTitleProperties()->BoldOff();
  axis->GetLabelProperties()->SetFontSize(font - 2);
  axis->SetGridVisible(true);
  axis->GetGridPen()->SetColorF(0.85, 0.85, 0.85);
  if (range) {
    axis->SetBehavior(vtkAxis::FIXED);
    axis->SetRange((*range)[0], (*range)[1]);
  }
}

}  // namespace

vtkSmartPointer<vtkImageData> render_line_chart_image(const ChartSpec& spec) {
  if (spec.series.empty()) throw std::invalid_argument("chart: no series");
  for (const Series& s : spec.series)
    if (s.x.size() != s.y.size() || s.x.empty())
      throw std::invalid_argument("chart: series '" + s.name + "' needs x and y of one length");

  OffscreenWindow window(spec.width, spec.height);
  vtkNew<vtkContextView> view;
  view->SetRenderWindow(window.window());
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);

  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  const int font = std::max(11, spec.height / 36);
  chart->SetTitle(spec.title);
  chart->GetTitleProperties()->SetFontSize(font + 2);
  style_axis(chart->GetAxis(vtkAxis::BOTTOM), spec.x_label, spec.log_x, font, spec.x_range);
  style_axis(chart->GetAxis(vtkAxis::LEFT), spec.y_label, spec.log_y, font, spec.y_range);

  std::vector<vtkSmartPointer<vtkTable>> tables;  // the plots keep references too
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const Series& s = spec.series[i];
    tables.push_back(series_table(s));
    const auto color = s.color.value_or(palette_color(i));
    const bool markers = s.style != SeriesStyle::kLine;
    vtkPlot* plot = chart->AddPlot(markers && s.style == SeriesStyle::kPoints ? vtkChart::POINTS
                                                                              : vtkChart::LINE);
    plot->SetInputData(tables.back(), 0, 1);
    plot->SetColor(color[0], color[1], color[2]);
    plot->SetWidth(float(s.line_width));
    plot->SetLabel(s.name);
    if (auto* points = vtkPlotPoints::SafeDownCast(plot)) {
      points->SetMarkerStyle(markers ? vtkPlotPoints::CIRCLE : vtkPlotPoints::NONE);
      points->SetMarkerSize(float(s.marker_size));
    }
  }
  chart->SetShowLegend(spec.legend);
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
  chart->GetLegend()->SetLabelSize(font);

  // Log axes: the first render fits the axis ranges, after which VTK activates the log scale
  // and re-caches the plots' (log) coordinates; only the second render draws them where the
  // axes say (one render left log-log charts without their data).
  if (spec.log_x || spec.log_y) window.render_rgb();
  return window.render_rgb();
}

void render_line_chart(const ChartSpec& spec, const std::string& path) {
  write_png(render_line_chart_image(spec), path);
}

}  // namespace rwmi::vis
