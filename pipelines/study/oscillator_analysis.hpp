#pragma once
// The analysis of the oscillating particle bed (paper §4): for each shape, its realizations'
// z-profiles → σ(t) → Eq. 38 → D_α (dispersion_fit.hpp); its shape features at R = 5 δx
// (solver/imaging/shape_features.hpp, what `rwmi shape --radius 5` prints); Table 1 and the
// Spearman correlations of the features with D_α (Eq. 45). Writes into `out_dir`:
//   table1.csv, table1.md, spearman.csv, spearman.png, spearman_paper.csv,
//   sigma_<shape>.csv and sigma_<shape>.png per shape.
// Called by `rwmi study analyse` (finished runs) and `rwmi study oscillator` (after the runs).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipelines/study/dispersion_fit.hpp"

namespace rwmi::study {

struct ShapeRuns {
  std::string name;                                 // e.g. "sphere", "A", ..., "D"
  std::filesystem::path shape_file;                 // metaball shape file (JSON)
  std::vector<std::filesystem::path> realizations;  // folders with profile_z.csv, dispersion.csv
};

struct OscillatorAnalysisInput {
  std::vector<ShapeRuns> shapes;
  double radius = 5e-3;         // R [m]: the volume-equivalent radius of the bodies (Eq. 38)
  double feature_radius = 5.0;  // shape features at this equivalent radius (paper: 5 δx)
  std::filesystem::path out_dir;
  LinearRangeOptions linear_range;
  bool charts = true;  // the PNG figures (VTK, off-screen)
};

// The five shape features of Table 1.
struct ShapeFeatureRow {
  double sphericity = 0.0, circularity = 0.0, dns = 0.0, csf = 0.0, max_projected_area = 0.0;
};

struct Table1Row {
  std::string shape;
  ShapeFeatureRow features;
  DispersionAnalysis dispersion;
  std::optional<ShapeFeatureRow> paper_features;  // Table 1 of the paper, for sphere and A-D
  std::optional<double> paper_D_alpha;
};

struct OscillatorAnalysis {
  std::vector<Table1Row> table;
  std::vector<std::string> spearman_variables;  // sphericity, ..., max_projected_area, D_alpha
  std::vector<std::vector<double>> spearman;    // over the shapes of `table`
};

OscillatorAnalysis analyse_oscillator(const OscillatorAnalysisInput& input);

// data/particles of the source tree (where the shipped shape files sphere, A-D live).
std::filesystem::path default_particles_dir();

// The paper's Table 1 row of a shape name ("sphere", "A".."D"; case-insensitive, "Particle A"
// too), if it has one.
std::optional<ShapeFeatureRow> paper_table1_features(const std::string& shape);
std::optional<double> paper_table1_D_alpha(const std::string& shape);

}  // namespace rwmi::study
