// The random-walk stress sweep (walk_stress.hpp): tables, figure and findings.
#include "pipelines/stress/walk_stress.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "pipelines/stress/stress_output.hpp"

namespace rwmi::stress {

namespace fs = std::filesystem;

namespace {

struct WalkSweep {
  std::vector<std::string> shapes = {"sphere", "D"};
  std::vector<double> gaps, ratios;
  long particles = 0;
  int max_steps = 0;
};

WalkSweep walk_sweep(Sweep sweep) {
  WalkSweep s;
  if (sweep == Sweep::kQuick) {
    s.gaps = {0.2};
    s.ratios = {0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0};
    s.particles = 50000;
    s.max_steps = 100;
  } else {
    s.gaps = {0.1, 0.2, 0.5};
    s.ratios = {0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0, 5.0};
    s.particles = 200000;
    s.max_steps = 400;
  }
  return s;
}

// Uniform within its statistics: chi^2 below its 0.999 quantile, gap bias within 3.3 sigma.
bool stays_uniform(const GapResult& r) {
  return r.chi2 <= r.chi2_critical && std::abs(r.gap_bias) <= 3.3 * r.gap_bias_sigma;
}

Table walk_table(const std::vector<GapResult>& rows) {
  Table t;
  t.header = {
      "shape",     "gap_over_Req", "step_over_gap",   "step_over_Req",      "steps",
      "particles", "ledger_exact", "inside_max",      "reflected_per_step", "returned_per_step",
      "chi2",      "dof",          "chi2_crit_0.999", "gap_bias",           "gap_bias_sigma",
      "uniform"};
  for (const GapResult& r : rows)
    t.rows.push_back({r.settings.shape, number(r.settings.gap), number(r.settings.step_ratio),
                      number(r.step_over_radius), std::to_string(r.steps),
                      std::to_string(r.settings.particles), r.ledger_exact ? "1" : "0",
                      std::to_string(r.inside_max), number(r.reflected_per_step, 3),
                      number(r.returned_per_step, 3), number(r.chi2, 4), std::to_string(r.dof),
                      number(r.chi2_critical, 4), number(r.gap_bias, 3),
                      number(r.gap_bias_sigma, 2), stays_uniform(r) ? "1" : "0"});
  return t;
}

// Per (shape, gap): the largest swept ratio below which every ratio stayed uniform.
void walk_findings(const std::vector<GapResult>& rows, StressReport& report) {
  std::map<std::string, std::pair<double, bool>> right;  // key -> (largest good, broken yet)
  for (const GapResult& r : rows) {
    if (!r.ledger_exact || r.inside_max > 0) {
      report.passed = false;
      report.findings.push_back("FAIL ledger/inside: " + r.settings.shape + " gap " +
                                number(r.settings.gap) + " step/gap " +
                                number(r.settings.step_ratio));
    }
    const std::string key = r.settings.shape + ", gap " + number(r.settings.gap) + " R_eq";
    auto& [good, broken] = right.try_emplace(key, 0.0, false).first->second;
    if (!stays_uniform(r)) broken = true;
    if (!broken) good = r.settings.step_ratio;
  }
  for (const auto& [key, g] : right)
    report.findings.push_back("walk " + key + ": uniform up to step/gap " + number(g.first) +
                              (g.second ? "" : " (every swept ratio)"));
}

vis::ChartSpec walk_chart(const std::vector<GapResult>& rows) {
  vis::ChartSpec spec;
  spec.title = "Random walk between two bodies: uniformity";
  spec.x_label = "log10 step length sqrt(2 D dt) / R_eq";
  spec.y_label = "log10 chi^2 / its 0.999 quantile";
  std::map<std::string, vis::Series> series;
  for (const GapResult& r : rows) {
    vis::Series& s = series[r.settings.shape + " gap " + number(r.settings.gap) + " R"];
    s.style = vis::SeriesStyle::kLinePoints;
    s.x.push_back(std::log10(r.step_over_radius));
    s.y.push_back(std::log10(std::max(r.chi2 / r.chi2_critical, 1e-3)));
  }
  for (auto& [name, s] : series) {
    s.name = name;
    spec.series.push_back(s);
  }
  vis::Series limit;
  limit.name = "critical (0.999)";
  double lo = 1e300, hi = 0.0;
  for (const GapResult& r : rows) {
    lo = std::min(lo, r.step_over_radius);
    hi = std::max(hi, r.step_over_radius);
  }
  limit.x = {std::log10(lo), std::log10(hi)};
  limit.y = {0.0, 0.0};
  limit.color = std::array<double, 3>{0.3, 0.3, 0.3};
  spec.series.push_back(limit);
  return spec;
}

}  // namespace

StressReport run_walk_stress(Sweep sweep_tier, const fs::path& out_dir) {
  const WalkSweep sweep = walk_sweep(sweep_tier);
  fs::create_directories(out_dir);
  StressReport report;
  std::vector<GapResult> rows;
  for (const std::string& shape : sweep.shapes)
    for (double gap : sweep.gaps)
      for (double ratio : sweep.ratios) {
        GapSettings s;
        s.shape = shape;
        s.gap = gap;
        s.step_ratio = ratio;
        s.particles = sweep.particles;
        s.max_steps = sweep.max_steps;
        s.seed = 7 + 1000 * rows.size();  // independent samples for every case
        rows.push_back(run_gap_walk(s));
      }
  walk_findings(rows, report);
  const Table t = walk_table(rows);
  write_file(out_dir / "walk_gap.csv", csv_text(t), report.files);
  report.markdown =
      "## Random walk between two bodies\n\n" + markdown_text(t) + "\n## Findings\n\n";
  for (const std::string& f : report.findings) report.markdown += "- " + f + "\n";
  write_file(out_dir / "walk_stress.md", report.markdown, report.files);
  write_chart(out_dir / "walk_gap.png", walk_chart(rows), report.files);
  return report;
}

}  // namespace rwmi::stress
