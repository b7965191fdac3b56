#include "vis/boundary_chart.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "solver/common/error.hpp"
#include "solver/io/csv_series.hpp"
#include "solver/scene/run_summary.hpp"

namespace rwmi::vis {

namespace {

std::size_t column_of(const std::vector<std::string>& header, const std::string& name,
                      const std::string& csv) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  std::string names;
  for (const auto& h : header) names += (names.empty() ? "" : ",") + h;
  throw InputError(csv, name, "a column of the header row: " + names);
}

bool parse(const std::vector<std::string>& f, std::size_t c, double& v) {
  if (c >= f.size()) return false;
  char* end = nullptr;
  v = std::strtod(f[c].c_str(), &end);
  return end != f[c].c_str() && std::isfinite(v);
}

}  // namespace

Series read_csv_series(const std::string& csv, const std::string& x_column,
                       const std::string& y_column, double y_scale) {
  std::ifstream in(csv);
  std::string line;
  if (!in || !std::getline(in, line))
    throw InputError(csv, "unreadable", "a readable CSV file with a header row");
  const auto header = io::split_csv_line(line);
  const std::size_t xc = column_of(header, x_column, csv), yc = column_of(header, y_column, csv);
  Series s;
  s.name = y_column;
  long row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto f = io::split_csv_line(line);
    double x = 0, y = 0;
    if (!parse(f, xc, x))
      throw InputError(csv + ":" + std::to_string(row), line, "a number in column " + x_column);
    if (!parse(f, yc, y)) continue;
    s.x.push_back(x);
    s.y.push_back(y * y_scale);
  }
  if (s.x.empty()) throw InputError(csv, "no data rows", "at least one row with numbers");
  return s;
}

ChartSpec boundary_height_chart(const std::string& run_csv, const std::string& experiment_csv,
                                const std::string& title) {
  ChartSpec spec;
  spec.title = title;
  spec.x_label = "time [s]";
  spec.y_label = "boundary height [mm]";
  Series projected = read_csv_series(run_csv, "time", "height", 1e3);
  projected.name = "simulation (side view, averaged)";
  Series columns = read_csv_series(run_csv, "time", "height_3d", 1e3);
  columns.name = "simulation (3D columns outside the body)";
  columns.line_width = 1.0;
  spec.series = {projected, columns};
  if (!experiment_csv.empty()) {
    Series e = read_csv_series(experiment_csv, "time", "height", 1e3);
    e.name = "experiment";
    e.style = SeriesStyle::kPoints;
    spec.series.push_back(e);
  }
  // Heights from a little below the lowest to a third above the highest: room for the legend.
  double lo = projected.y.front(), hi = lo;
  for (const Series& series : spec.series)
    for (double y : series.y) lo = std::min(lo, y), hi = std::max(hi, y);
  const double span = std::max(hi - lo, 1.0);
  spec.y_range = std::array<double, 2>{lo - 0.1 * span, hi + 0.35 * span};
  return spec;
}

void BoundaryChartObserver::finish(scene::RunSummary& summary) {
  const auto csv = dir_ / "boundary_height.csv";
  if (!std::filesystem::exists(csv)) return;
  const auto png = dir_ / "boundary_height.png";
  render_line_chart(boundary_height_chart(csv.string(), "", title_), png.string());
  summary.observer_text += "boundary height chart: " + png.string() + "\n";
}

}  // namespace rwmi::vis
