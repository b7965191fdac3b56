#include "pipelines/stability/coupled_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "pipelines/study/study_charts.hpp"
#include "solver/common/error.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/io/csv_series.hpp"

namespace rwmi::stability {
namespace {

using coupling::BounceBack;
using lbm::Collision;

// "0.5006", "0.51", "1": tau without trailing zeros.
std::string tau_label(double tau) {
  return format_printf("%.6g", tau);
}

const StabilityEntry* find(const std::vector<StabilityEntry>& map, double tau, Collision c,
                           BounceBack rule) {
  for (const StabilityEntry& e : map)
    if (e.c.tau == tau && e.c.collision == c && e.c.rule == rule) return &e;
  return nullptr;
}

// The distinct values of one field of the map's cases, in first-seen order.
template <class T, class Field>
std::vector<T> distinct(const std::vector<StabilityEntry>& map, Field field) {
  std::vector<T> out;
  for (const StabilityEntry& e : map)
    if (std::find(out.begin(), out.end(), field(e.c)) == out.end()) out.push_back(field(e.c));
  return out;
}

std::vector<double> taus_of(const std::vector<StabilityEntry>& map) {
  return distinct<double>(map, [](const DrivenSphereCase& c) { return c.tau; });
}
std::vector<Collision> collisions_of(const std::vector<StabilityEntry>& map) {
  return distinct<Collision>(map, [](const DrivenSphereCase& c) { return c.collision; });
}
std::vector<BounceBack> rules_of(const std::vector<StabilityEntry>& map) {
  return distinct<BounceBack>(map, [](const DrivenSphereCase& c) { return c.rule; });
}

// The cell text of the Markdown table: "0.12 (Re 3.0e+03)", "< 0.005", ">= 0.3".
std::string table_cell(const StabilityEntry& e, const DrivenSphereSettings& s) {
  if (e.max_stable_u <= 0.0) return "< " + format_printf("%.3g", s.u_low);
  const std::string u = format_printf("%.3g", e.max_stable_u);
  const std::string re =
      format_printf("%.3g", particle_reynolds(e.max_stable_u, s.radius, e.c.tau));
  return (e.note.empty() ? "" : ">= ") + u + " (Re " + re + ")";
}

}  // namespace

CoupledMapOptions coupled_map_options(bool quick) {
  CoupledMapOptions o;
  o.collisions = {Collision::kBgk, Collision::kTrt, Collision::kRegularized};
  o.rules = {BounceBack::kLinear, BounceBack::kVelocityInterpolated, BounceBack::kHalfway};
  if (quick) {
    o.taus = {0.5006, 0.51, 0.6, 1.0};
    o.settings.resolution = 0.25;
    o.settings.distance = 10.0;
    o.settings.min_steps = 1000;
  } else {
    o.taus = {0.5006, 0.501, 0.505, 0.51, 0.55, 0.6, 0.8, 1.0};
  }
  return o;
}

std::vector<StabilityEntry> run_coupled_map(
    const CoupledMapOptions& options, const std::function<void(const StabilityEntry&)>& progress) {
  std::vector<StabilityEntry> map;
  for (double tau : options.taus)
    for (Collision c : options.collisions)
      for (BounceBack rule : options.rules) {
        map.push_back(largest_stable_velocity({c, rule, tau}, options.settings));
        if (progress) progress(map.back());
      }
  return map;
}

namespace {

// The row's cells by the header's column names.
struct CsvRow {
  const std::vector<std::string>& names;
  std::vector<std::string> cells;
  const std::filesystem::path& path;
  std::size_t line;
  const std::string& text(const std::string& name) const {
    for (std::size_t k = 0; k < names.size() && k < cells.size(); ++k)
      if (names[k] == name) return cells[k];
    throw InputError(path.string() + " line " + std::to_string(line), name,
                     "a row with every column of the header " + std::string(kCoupledHeader));
  }
  double number(const std::string& name) const {
    const std::string& t = text(name);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || !std::isfinite(v))
      throw InputError(path.string() + " line " + std::to_string(line) + " column " + name, t,
                       "a finite number");
    return v;
  }
};

Collision collision_named(const CsvRow& row) {
  return lbm::parse_collision(row.path.string() + " column collision", row.text("collision"));
}

BounceBack rule_named(const CsvRow& row) {
  const std::string& name = row.text("bounce_back");
  for (BounceBack r :
       {BounceBack::kLinear, BounceBack::kVelocityInterpolated, BounceBack::kHalfway})
    if (name == coupling::bounce_back_name(r)) return r;
  throw InputError(row.path.string() + " column bounce_back", name, "linear, ibb or halfway");
}

}  // namespace

std::vector<StabilityEntry> read_coupled_csv(const std::filesystem::path& path,
                                             DrivenSphereSettings& settings) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line))
    throw InputError("--from-csv", path.string(), "a readable stability_coupled.csv");
  const std::vector<std::string> names = io::split_csv_line(line);
  std::vector<StabilityEntry> map;
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    if (line.empty() || line.rfind("tau,", 0) == 0) continue;  // joined files: repeated headers
    const CsvRow row{names, io::split_csv_line(line), path, n};
    StabilityEntry e;
    e.c = {collision_named(row), rule_named(row), row.number("tau")};
    e.max_stable_u = row.number("max_stable_u");
    e.first_unstable_u = row.number("first_unstable_u");
    e.drag_ratio = row.number("drag_ratio");
    e.runs = static_cast<int>(row.number("runs"));
    e.wall_s = row.number("wall_s");
    e.note = row.text("note");
    e.failure = row.text("failure");
    if (map.empty()) {
      settings.radius = row.number("radius");
      settings.distance = row.number("distance");
      settings.min_steps = static_cast<long>(row.number("min_steps"));
      settings.u_low = row.number("u_low");
      settings.u_high = row.number("u_high");
      settings.resolution = row.number("resolution");
    }
    map.push_back(e);
  }
  return map;
}

void write_coupled_csv(const std::filesystem::path& path, const std::vector<StabilityEntry>& map,
                       const DrivenSphereSettings& s) {
  std::ostringstream out;
  out << kCoupledHeader << '\n';
  for (const StabilityEntry& e : map)
    out << tau_label(e.c.tau) << ',' << lbm::to_string(e.c.collision) << ','
        << coupling::bounce_back_name(e.c.rule) << ',' << format_printf("%.4g", e.max_stable_u)
        << ',' << format_printf("%.4g", particle_reynolds(e.max_stable_u, s.radius, e.c.tau)) << ','
        << format_printf("%.4g", e.first_unstable_u) << ',' << format_printf("%.4g", e.drag_ratio)
        << ',' << e.runs << ',' << format_printf("%.3g", e.wall_s) << ',' << s.radius << ','
        << s.distance << ',' << s.min_steps << ',' << e.note << ',' << e.failure << '\n';
  io::write_text_atomically(path, out.str());
}

void write_coupled_table(const std::filesystem::path& path, const std::vector<StabilityEntry>& map,
                         const DrivenSphereSettings& s, const std::string& command) {
  std::ostringstream out;
  out << "Largest stable lattice velocity u = U dt/dx (particle Re = 2 R u / nu) of a sphere of "
         "radius "
      << s.radius << " dx driven through fluid at rest in a periodic 6R x 4R x 4R box over "
      << s.distance << " cells (at least " << s.min_steps << " steps); bisection in log u over ["
      << s.u_low << ", " << s.u_high << "] to " << 100 * s.resolution << " %. Produced by `"
      << command << "`.\n\n| tau | bounce-back |";
  const std::vector<Collision> collisions = collisions_of(map);
  for (Collision c : collisions) out << ' ' << lbm::to_string(c) << " |";
  out << "\n|---|---|";
  for (std::size_t k = 0; k < collisions.size(); ++k) out << "---|";
  out << '\n';
  for (double tau : taus_of(map))
    for (BounceBack rule : rules_of(map)) {
      out << "| " << tau_label(tau) << " | " << coupling::bounce_back_name(rule) << " |";
      for (Collision c : collisions) {
        const StabilityEntry* e = find(map, tau, c, rule);
        out << ' ' << (e ? table_cell(*e, s) : std::string("-")) << " |";
      }
      out << '\n';
    }
  io::write_text_atomically(path, out.str());
}

std::vector<std::filesystem::path> write_coupled_heatmaps(const std::filesystem::path& dir,
                                                          const std::vector<StabilityEntry>& map) {
  std::vector<std::string> rows, columns;
  for (double tau : taus_of(map)) rows.push_back("tau " + tau_label(tau));
  const std::vector<Collision> collisions = collisions_of(map);
  for (Collision c : collisions) columns.push_back(lbm::to_string(c));
  double top = 0.0;
  for (const StabilityEntry& e : map) top = std::max(top, e.max_stable_u);
  study::HeatmapRange range{0.0, top > 0.0 ? top : 1.0, "%.3f", "%.2f"};
  std::vector<std::filesystem::path> written;
  for (BounceBack rule : rules_of(map)) {
    std::vector<std::vector<double>> values;
    for (double tau : taus_of(map)) {
      values.emplace_back();
      for (Collision c : collisions) {
        const StabilityEntry* e = find(map, tau, c, rule);
        values.back().push_back(e ? e->max_stable_u : NAN);
      }
    }
    const std::string name = coupling::bounce_back_name(rule);
    written.push_back(dir / ("stability_coupled_" + name + ".png"));
    study::write_heatmap(written.back(),
                         "Largest stable lattice velocity, driven sphere, " + name + " rule", rows,
                         columns, values, range);
  }
  return written;
}

}  // namespace rwmi::stability
