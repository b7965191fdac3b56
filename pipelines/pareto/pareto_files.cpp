// The files of `rwmi study pareto`; see pareto_files.hpp.
#include "pipelines/pareto/pareto_files.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "solver/common/error.hpp"
#include "solver/io/atomic_file.hpp"
#include "vis/chart.hpp"

namespace rwmi::pareto {
namespace {

namespace fs = std::filesystem;

// Cells hold no commas or line breaks (the readers split at commas).
std::string cell(std::string text) {
  for (char& ch : text) {
    if (ch == ',') ch = ';';
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  return text;
}

std::string number_cell(double v) {
  return std::isfinite(v) ? format_printf("%.6g", v) : "nan";
}

const Case* find(const std::vector<Case>& cases, const std::string& name) {
  for (const Case& c : cases)
    if (c.name == name) return &c;
  return nullptr;
}

std::string percent(double error) {
  return std::isfinite(error) ? format_printf("%.3g %%", 100 * error) : "-";
}

std::string table_row(const Sample& s) {
  return "| " + s.setting + " | " + format_printf("%.4g", s.wall_time_s) + " | " +
         percent(s.error) + " | " + format_printf("%.1f", s.peak_rss_mib) + " |\n";
}

std::string selection_rows(const std::vector<Sample>& samples) {
  std::string md =
      "| error within | fastest setting | wall time [s] | error | peak RSS [MiB] |\n"
      "|---|---|---|---|---|\n";
  for (double bound : {0.01, 0.05}) {
    const auto best = fastest_within(samples, bound);
    md += "| " + format_printf("%.0f %%", 100 * bound) + " ";
    md += best ? table_row(samples[*best]) : "| none | - | - | - |\n";
  }
  return md;
}

// "72 settings: 70 ok, 2 unstable" and the settings that did not finish, with why.
std::string status_lines(const std::vector<Sample>& samples) {
  std::string counts, unfinished;
  for (RunStatus st :
       {RunStatus::kOk, RunStatus::kUnstable, RunStatus::kFailed, RunStatus::kTimeout}) {
    const auto n = std::count_if(samples.begin(), samples.end(),
                                 [&](const Sample& s) { return s.status == st; });
    if (n > 0) counts += (counts.empty() ? "" : ", ") + std::to_string(n) + " " + to_string(st);
  }
  for (const Sample& s : samples)
    if (s.status != RunStatus::kOk)
      unfinished +=
          "  - " + s.setting + ": " + to_string(s.status) + " (" + s.detail.substr(0, 200) + ")\n";
  std::string md = "- settings: " + std::to_string(samples.size()) + " (" + counts + ")\n";
  if (!unfinished.empty()) md += "- not measured:\n" + unfinished;
  return md;
}

std::string case_section(const Case& c, const std::vector<Sample>& samples) {
  std::string md = "## " + c.name + ": " + c.title + "\n\n";
  md += "- reference: " + c.reference + "\n- error measure: " + c.error_measure + "\n";
  md += status_lines(samples);
  md += "- chart: pareto_" + c.name + ".png (in the study folder)\n\n";
  md += selection_rows(samples);
  md +=
      "\nPareto front (no other setting is both faster and more accurate):\n\n"
      "| setting | wall time [s] | error | peak RSS [MiB] |\n|---|---|---|---|\n";
  for (std::size_t i : pareto_front(samples)) md += table_row(samples[i]);
  return md + "\n";
}

// Log axes need positive values: exact zeros are drawn at the floor.
double positive(double v, double floor) {
  return std::max(v, floor);
}

vis::Series level_line(const std::string& name, double level, double x0, double x1,
                       std::size_t colour) {
  vis::Series s;
  s.name = name;
  s.x = {x0, x1};
  s.y = {level, level};
  s.style = vis::SeriesStyle::kLine;
  s.line_width = 1.0;
  s.color = vis::palette_color(colour);
  return s;
}

}  // namespace

std::string pareto_csv_header() {
  return "case,setting,wall_time_s,error,reference,error_measure,peak_rss_mib,status,on_front,"
         "detail";
}

std::vector<Sample> samples_of(const std::vector<Sample>& samples, const std::string& name) {
  std::vector<Sample> out;
  for (const Sample& s : samples)
    if (s.case_name == name) out.push_back(s);
  return out;
}

std::string pareto_csv(const std::vector<Case>& cases, const std::vector<Sample>& samples) {
  std::string text = pareto_csv_header() + "\n";
  std::set<std::pair<std::string, std::string>> on_front;
  for (const Case& c : cases) {
    const std::vector<Sample> mine = samples_of(samples, c.name);
    for (std::size_t i : pareto_front(mine)) on_front.insert({c.name, mine[i].setting});
  }
  for (const Sample& s : samples) {
    const Case* c = find(cases, s.case_name);
    text += cell(s.case_name) + "," + cell(s.setting) + "," + number_cell(s.wall_time_s) + "," +
            number_cell(s.error) + "," + cell(c ? c->reference : "") + "," +
            cell(c ? c->error_measure : "") + "," + number_cell(s.peak_rss_mib) + "," +
            to_string(s.status) + "," + (on_front.count({s.case_name, s.setting}) ? "1" : "0") +
            "," + cell(s.detail) + "\n";
  }
  return text;
}

std::string accuracy_markdown(const std::vector<Case>& cases, const std::vector<Sample>& samples,
                              const StudyDescription& how) {
  std::string md = "# Run time against error\n\n";
  md += "Generated by `" + how.command + "` (sweep " + how.sweep + ", " +
        std::to_string(how.threads) + " OpenMP threads per setting, " +
        format_printf("%.0f", how.total_wall_time_s) + " s in all). ";
  md +=
      "Each setting runs in its own process; its wall time is that of the case's run "
      "(steady clock), its memory the process's peak resident set. The error is a fraction "
      "of the reference, shown in %. Regenerate with `rwmi study pareto --quick --out DIR` "
      "and copy DIR/accuracy.md here; pareto.csv in DIR has every setting.\n\n";
  for (const Case& c : cases) md += case_section(c, samples_of(samples, c.name));
  return md;
}

bool write_pareto_chart(const fs::path& path, const Case& c,
                        const std::vector<Sample>& case_samples) {
  vis::Series points, front;
  points.name = "settings";
  points.style = vis::SeriesStyle::kPoints;
  front.name = "Pareto front";
  front.style = vis::SeriesStyle::kLinePoints;
  for (const Sample& s : case_samples)
    if (measured(s)) {
      points.x.push_back(positive(s.wall_time_s, 1e-6));
      points.y.push_back(positive(s.error, 1e-16));
    }
  if (points.x.empty()) return false;
  for (std::size_t i : pareto_front(case_samples)) {
    front.x.push_back(positive(case_samples[i].wall_time_s, 1e-6));
    front.y.push_back(positive(case_samples[i].error, 1e-16));
  }
  if (front.x.size() < 2) front.style = vis::SeriesStyle::kPoints;  // a line needs two points
  const auto [x0, x1] = std::minmax_element(points.x.begin(), points.x.end());
  vis::ChartSpec spec;
  spec.title = c.title + ": run time against error";
  spec.x_label = "wall time [s]";
  spec.y_label = "error (fraction)";
  spec.log_x = spec.log_y = true;
  // Room around the points (log axes fitted to the data clip the outermost markers), and the
  // 5 % level always in view.
  const auto [y0, y1] = std::minmax_element(points.y.begin(), points.y.end());
  spec.x_range = std::array<double, 2>{*x0 / 1.5, *x1 * 1.5};
  spec.y_range = std::array<double, 2>{*y0 / 2, std::max(*y1, 0.05) * 2};
  spec.series = {points, front, level_line("1 % error", 0.01, *x0, *x1, 2),
                 level_line("5 % error", 0.05, *x0, *x1, 3)};
  vis::render_line_chart(spec, path.string());
  return true;
}

void write_study_files(const fs::path& out, const std::vector<Case>& cases,
                       const std::vector<Sample>& samples, const StudyDescription& how,
                       bool charts) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw OutputError(out.string(), ec.message(), ec.value());
  io::write_text_atomically(out / "pareto.csv", pareto_csv(cases, samples));
  if (charts)
    for (const Case& c : cases)
      write_pareto_chart(out / ("pareto_" + c.name + ".png"), c, samples_of(samples, c.name));
  io::write_text_atomically(out / "accuracy.md", accuracy_markdown(cases, samples, how));
}

}  // namespace rwmi::pareto
