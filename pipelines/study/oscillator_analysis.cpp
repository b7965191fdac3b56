#include "pipelines/study/oscillator_analysis.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "pipelines/study/spearman.hpp"
#include "pipelines/study/study_charts.hpp"
#include "pipelines/study/study_tables.hpp"
#include "solver/common/error.hpp"
#include "solver/imaging/shape_features.hpp"
#include "solver/shape/mass_properties.hpp"
#include "solver/shape/shape_file.hpp"

namespace rwmi::study {
namespace fs = std::filesystem;

namespace {

struct PaperRow {
  const char* name;
  ShapeFeatureRow features;
  double D_alpha;
};

// Paper Table 1 (φ, C_c, D_ns, CSF, A_m at R = 5 δx; D_α).
const PaperRow kPaperTable1[] = {
    {"sphere", {1.00, 1.00, 1.00, 1.00, 78.54}, 42738.54},
    {"a", {0.99, 0.99, 0.97, 0.90, 84.51}, 33778.02},
    {"b", {0.97, 0.98, 0.92, 0.73, 93.28}, 40102.24},
    {"c", {0.98, 0.99, 0.91, 0.68, 95.89}, 43746.82},
    {"d", {0.91, 0.97, 0.81, 0.51, 118.49}, 34747.87},
};

const PaperRow* paper_row(std::string name) {
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (name.rfind("particle ", 0) == 0) name = name.substr(9);
  if (name.rfind("particle_", 0) == 0) name = name.substr(9);
  for (const PaperRow& r : kPaperTable1)
    if (name == r.name) return &r;
  return nullptr;
}

ShapeFeatureRow features_of(const fs::path& shape_file, double radius) {
  const Metaball shape =
      scaled_to_equivalent_radius(read_shape_file(shape_file.string()).shape, radius);
  const ShapeFeatures f = compute_shape_features(shape);
  return {f.sphericity, f.circularity, f.dns, f.csf, f.max_projected_area};
}

void check_input(const OscillatorAnalysisInput& in) {
  if (in.shapes.empty()) throw InputError("shapes", "none", "one or more shapes with realizations");
  if (!(in.radius > 0.0 && std::isfinite(in.radius)))
    throw InputError("radius", format_number(in.radius), "a positive radius R [m]");
  if (!(in.feature_radius > 0.0 && std::isfinite(in.feature_radius)))
    throw InputError("feature_radius", format_number(in.feature_radius), "a positive radius");
  for (const ShapeRuns& s : in.shapes) {
    if (s.name.empty() || s.name.find_first_of(",/\\ \t\"") != std::string::npos)
      throw InputError("shape name", s.name, "a non-empty name without commas, slashes or blanks");
    if (s.realizations.empty())
      throw InputError("realizations of " + s.name, "none", "one or more realization folders");
    for (const ShapeRuns& o : in.shapes)
      if (&o != &s && o.name == s.name) throw InputError("shape name", s.name, "each shape once");
  }
}

std::vector<std::vector<double>> spearman_columns(const std::vector<Table1Row>& table, bool paper) {
  std::vector<std::vector<double>> v(6);
  for (const Table1Row& r : table) {
    const ShapeFeatureRow& f = paper ? *r.paper_features : r.features;
    v[0].push_back(f.sphericity);
    v[1].push_back(f.circularity);
    v[2].push_back(f.dns);
    v[3].push_back(f.csf);
    v[4].push_back(f.max_projected_area);
    v[5].push_back(paper ? *r.paper_D_alpha : r.dispersion.D_alpha);
  }
  return v;
}

}  // namespace

fs::path default_particles_dir() {
  return RWMI_STUDY_PARTICLES_DIR;
}

std::optional<ShapeFeatureRow> paper_table1_features(const std::string& shape) {
  const PaperRow* r = paper_row(shape);
  return r ? std::optional<ShapeFeatureRow>(r->features) : std::nullopt;
}

std::optional<double> paper_table1_D_alpha(const std::string& shape) {
  const PaperRow* r = paper_row(shape);
  return r ? std::optional<double>(r->D_alpha) : std::nullopt;
}

OscillatorAnalysis analyse_oscillator(const OscillatorAnalysisInput& in) {
  check_input(in);
  OscillatorAnalysis out;
  for (const ShapeRuns& s : in.shapes) {
    Table1Row row;
    row.shape = s.name;
    row.dispersion = analyse_dispersion(s.realizations, in.radius, in.linear_range);
    row.features = features_of(s.shape_file, in.feature_radius);
    row.paper_features = paper_table1_features(s.name);
    row.paper_D_alpha = paper_table1_D_alpha(s.name);
    out.table.push_back(std::move(row));
  }
  out.spearman_variables = {"sphericity", "circularity",        "dns",
                            "csf",        "max_projected_area", "D_alpha"};
  out.spearman = spearman_matrix(spearman_columns(out.table, false));
  fs::create_directories(in.out_dir);
  for (const Table1Row& r : out.table) {
    write_sigma_csv(in.out_dir / ("sigma_" + r.shape + ".csv"), r.dispersion);
    if (in.charts)
      write_sigma_chart(in.out_dir / ("sigma_" + r.shape + ".png"), r.shape, r.dispersion,
                        in.radius);
  }
  write_table1_csv(in.out_dir / "table1.csv", out.table);
  write_table1_md(in.out_dir / "table1.md", out.table, in);
  write_spearman_csv(in.out_dir / "spearman.csv", out.spearman_variables, out.spearman);
  const bool all_in_paper = std::all_of(out.table.begin(), out.table.end(), [](const Table1Row& r) {
    return r.paper_features.has_value();
  });
  if (all_in_paper)  // the same correlations from the paper's own Table 1, for comparison
    write_spearman_csv(in.out_dir / "spearman_paper.csv", out.spearman_variables,
                       spearman_matrix(spearman_columns(out.table, true)));
  if (in.charts)
    write_heatmap(in.out_dir / "spearman.png", "Spearman correlation: shape features and D_alpha",
                  {"sphericity", "circularity", "D_ns", "CSF", "A_m", "D_alpha"}, out.spearman);
  return out;
}

}  // namespace rwmi::study
