// rwmi chart DATA.csv --x COL --y COL[,COL...] --out FIG.png: a line chart of CSV columns
// (header row names the columns), e.g. sigma^2(t), profiles against Eqs. 31/34, run time
// versus error.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "pipelines/rwmi/commands.hpp"
#include "vis/boundary_chart.hpp"
#include "vis/chart.hpp"

namespace rwmi {
namespace {

struct ChartArguments {
  std::string csv, x, y, out, title, x_label, y_label, style = "line";
  std::vector<std::string> overlays;  // more CSVs with the same --x/--y columns, as points
  bool log_x = false, log_y = false;
  int width = 800, height = 600;
};

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string f;
  while (std::getline(in, f, sep)) {
    f.erase(0, f.find_first_not_of(" \t\r"));
    f.erase(f.find_last_not_of(" \t\r") + 1);
    out.push_back(f);
  }
  return out;
}

int chart(const ChartArguments& a) {
  std::ifstream in(a.csv);
  if (!in) throw InputError("DATA", a.csv, "a readable CSV file with a header row");
  std::string line;
  std::getline(in, line);
  const auto header = split(line, ',');
  auto column = [&](const std::string& name, const char* key) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw InputError(key, name, "a column of " + a.csv + ": " + line);
  };
  const std::size_t xc = column(a.x, "--x");
  std::vector<std::size_t> ycs;
  for (const auto& y : split(a.y, ',')) ycs.push_back(column(y, "--y"));
  if (ycs.empty()) throw InputError("--y", a.y, "one or more column names, comma separated");
  vis::SeriesStyle style = vis::SeriesStyle::kLine;
  if (a.style == "points")
    style = vis::SeriesStyle::kPoints;
  else if (a.style == "linepoints")
    style = vis::SeriesStyle::kLinePoints;
  else if (a.style != "line")
    throw InputError("--style", a.style, "line, points or linepoints");
  if (a.width < 64 || a.width > 8192 || a.height < 64 || a.height > 8192)
    throw InputError("--size", std::to_string(a.width) + "x" + std::to_string(a.height),
                     "width and height in [64, 8192]");

  vis::ChartSpec spec;
  spec.title = a.title;
  spec.x_label = a.x_label.empty() ? a.x : a.x_label;
  spec.y_label = a.y_label;
  spec.log_x = a.log_x;
  spec.log_y = a.log_y;
  spec.width = a.width;
  spec.height = a.height;
  for (std::size_t c : ycs) {
    vis::Series s;
    s.name = header[c];
    s.style = style;
    spec.series.push_back(s);
  }
  long row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto f = split(line, ',');
    auto value = [&](std::size_t c) {
      char* end = nullptr;
      const double v = c < f.size() ? std::strtod(f[c].c_str(), &end) : NAN;
      if (c >= f.size() || end == f[c].c_str() || !std::isfinite(v))
        throw InputError(a.csv + ":" + std::to_string(row), line, "numbers in every column used");
      return v;
    };
    const double x = value(xc);
    for (std::size_t k = 0; k < ycs.size(); ++k) {
      spec.series[k].x.push_back(x);
      spec.series[k].y.push_back(value(ycs[k]));
    }
  }
  if (spec.series[0].x.empty()) throw InputError("DATA", a.csv, "at least one data row");
  for (const std::string& overlay : a.overlays) {  // e.g. an experiment's time,height
    for (const auto& y : split(a.y, ',')) {
      vis::Series s = vis::read_csv_series(overlay, a.x, y);
      s.name = std::filesystem::path(overlay).stem().string() + ": " + y;
      s.style = vis::SeriesStyle::kPoints;
      spec.series.push_back(s);
    }
  }
  vis::render_line_chart(spec, a.out);
  std::printf("chart: %s (%zu series, %zu points each)\n", a.out.c_str(), spec.series.size(),
              spec.series[0].x.size());
  return kExitOk;
}

}  // namespace

void register_chart_command(CLI::App& app, CommandStatus& status) {
  auto args = std::make_shared<ChartArguments>();
  CLI::App* sub = app.add_subcommand("chart", "line chart of CSV columns, rendered off-screen");
  sub->add_option("DATA", args->csv, "CSV file with a header row")->required();
  sub->add_option("--x", args->x, "column for the horizontal axis")->required();
  sub->add_option("--y", args->y, "column(s) to plot, comma separated")->required();
  sub->add_option("--out", args->out, "output PNG")->required();
  sub->add_option("--title", args->title, "chart title");
  sub->add_option("--xlabel", args->x_label, "x axis title (default: the column name)");
  sub->add_option("--ylabel", args->y_label, "y axis title");
  sub->add_option("--style", args->style, "line (default), points or linepoints");
  sub->add_option("--overlay", args->overlays,
                  "another CSV with the same --x/--y columns drawn as points (e.g. an experiment "
                  "curve time,height over boundary_height.csv); repeatable");
  sub->add_flag("--logx", args->log_x, "logarithmic x axis");
  sub->add_flag("--logy", args->log_y, "logarithmic y axis");
  sub->add_option("--width", args->width, "pixels (default 800)");
  sub->add_option("--height", args->height, "pixels (default 600)");
  sub->callback([args, &status]() { run_reporting_errors(status, [&] { return chart(*args); }); });
}

}  // namespace rwmi
