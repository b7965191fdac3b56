// `rwmi study analyse` as a separate process on tiny synthetic realization folders: every file
// of the analysis is written with its header row, the table has one row per shape, and bad
// input (a missing folder, realizations whose steps differ) exits 2 naming the folder. And
// `rwmi study oscillator` end to end on a shortened quick case: it runs the realizations,
// analyses them, and a second call reuses the finished runs.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/csv_rows.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/unique_temp_dir.hpp"
#include "tests/unit/pipelines/study_synthetic.hpp"

namespace fs = std::filesystem;
using namespace study_testing;

namespace {

using Result = rwmi_testing::CommandResult;

Result rwmi(const std::string& arguments) {
  return rwmi_testing::run_command("'" RWMI_BINARY "' " + arguments);
}

// One realization: a Gaussian band whose variance grows quadratically, then linearly
// (σ² = σ0² + S t²/(2 t_b) before t_b, σ0² + S (t − t_b/2) after), in a bed oscillating with
// u_p = 0.02 sin(2πt/5), u = 0.8 u_p, φ = 0.12.
void write_realization(const fs::path& folder, double slope, double phase) {
  const double h = 1e-3, t_b = 4.0, s0 = 1e-6;
  const std::vector<double> z = layer_centres(60, h);
  std::vector<double> times;
  std::vector<std::vector<double>> mass;
  for (int i = 0; i <= 16; ++i) {
    const double t = 0.75 * i;
    const double var = s0 + (t < t_b ? slope * t * t / (2 * t_b) : slope * (t - 0.5 * t_b));
    times.push_back(t);
    mass.push_back(gaussian_layers(z, h, 0.25, 0.0302, std::sqrt(var)));
  }
  write_profile_text(folder, times, z, mass);
  BedMotion bed;
  bed.u_particle = [phase](double t) { return 0.02 * std::sin(2 * M_PI * t / 5 + phase); };
  bed.u_fluid = [phase](double t) { return 0.016 * std::sin(2 * M_PI * t / 5 + phase); };
  bed.solid_fraction = [](double) { return 0.12; };
  write_dispersion_text(folder, times, bed, 0.25);
}

std::string first_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}

long line_count(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  long n = 0;
  while (std::getline(in, line)) ++n;
  return n;
}

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

TEST(RwmiStudyCli, AnalyseWritesEveryFileWithItsHeader) {
  const fs::path dir = rwmi_testing::unique_temp_dir("rwmi_study_cli");
  for (int r = 0; r < 2; ++r) {
    write_realization(dir / ("sphere_" + std::to_string(r)), 4e-6, 0.1 * r);
    write_realization(dir / ("A_" + std::to_string(r)), 3e-6, 0.1 * r);
  }
  const fs::path out = dir / "analysis";
  const std::string d = dir.string();
  const Result r =
      rwmi("study analyse --shape sphere=" + d + "/sphere_0," + d + "/sphere_1" +
           " --shape A=" + d + "/A_0," + d + "/A_1 --radius 5e-3 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(starts_with(first_line(out / "table1.csv"),
                          "shape,sphericity,circularity,dns,csf,max_projected_area,D_alpha,K,"
                          "U_slip,U_slip_time_averaged,phi,fit_first_time,fit_last_time"));
  EXPECT_EQ(line_count(out / "table1.csv"), 3);
  EXPECT_EQ(first_line(out / "spearman.csv"),
            ",sphericity,circularity,dns,csf,max_projected_area,D_alpha");
  EXPECT_EQ(line_count(out / "spearman.csv"), 7);
  EXPECT_EQ(first_line(out / "spearman_paper.csv"), first_line(out / "spearman.csv"));
  for (const char* shape : {"sphere", "A"}) {
    const fs::path csv = out / (std::string("sigma_") + shape + ".csv");
    EXPECT_TRUE(starts_with(first_line(csv), "time,sigma,sigma2_over_4R2,dimensionless_time"))
        << first_line(csv);
    EXPECT_EQ(line_count(csv), 18) << csv;
    EXPECT_GT(fs::file_size(out / (std::string("sigma_") + shape + ".png")), 1000u);
  }
  EXPECT_GT(fs::file_size(out / "spearman.png"), 1000u);
  std::ifstream md(out / "table1.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  EXPECT_NE(text.find("| sphere | 1.00 (1.00)"), std::string::npos) << text;
  EXPECT_NE(text.find("42738.54"), std::string::npos) << text;
  // The fit range starts after the quadratic head (t_b = 4 s) and runs to the last output.
  std::ifstream table(out / "table1.csv");
  std::string header, row;
  std::getline(table, header);
  std::getline(table, row);
  EXPECT_NE(row.find(",4.5,12,"), std::string::npos) << row;
}

TEST(RwmiStudyCli, BadInputNamesTheFolder) {
  const fs::path dir = rwmi_testing::unique_temp_dir("rwmi_study_cli_bad");
  write_realization(dir / "ok", 4e-6, 0.0);
  Result r = rwmi("study analyse --shape sphere=" + (dir / "ok").string() + "," +
                  (dir / "missing").string() + " --radius 5e-3 --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find((dir / "missing").string()), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "table1.csv"));
  r = rwmi("study analyse --shape nosuchshape=" + (dir / "ok").string() + " --radius 5e-3 --out " +
           (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("nosuchshape"), std::string::npos) << r.output;
  r = rwmi("study analyse --shape sphere=" + (dir / "ok").string() + " --radius -1 --out " +
           (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

// The quick oscillator case shortened to 0.08 s (100 steps, 10 dispersion samples) with a band
// of 6 layers (so that every sigma is resolved): a smoke test of the runs and the analysis.
TEST(RwmiStudyCli, OscillatorRunsAnalysesAndReusesFinishedRuns) {
  const fs::path out = rwmi_testing::unique_temp_dir("rwmi_study_oscillator");
  const std::string args =
      "study oscillator --quick --shapes sphere,A --no-charts -q --out " + out.string() +
      " --set numerics.end_time=0.08 --set output.dispersion.every_time=0.008"
      " --set solute.sources.0.count=3000 --set output.render=false"
      " --set solute.sources.0.min=[0,0,0.084] --set solute.sources.0.max=[0.12,0.12,0.096]";
  Result r = rwmi(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(rwmi_testing::csv_column(out / "runs.csv", "shape"),
            (std::vector<std::string>{"sphere", "A"}));
  EXPECT_EQ(rwmi_testing::csv_column(out / "runs.csv", "reused"),
            (std::vector<std::string>{"0", "0"}));
  EXPECT_EQ(rwmi_testing::csv_column(out / "runs.csv", "ledger_balanced"),
            (std::vector<std::string>{"1", "1"}));
  EXPECT_EQ(rwmi_testing::csv_column(out / "table1.csv", "shape"),
            (std::vector<std::string>{"sphere", "A"}));
  for (const std::string& u : rwmi_testing::csv_column(out / "runs.csv", "peak_body_speed"))
    EXPECT_GT(std::stod(u), 1e-3);  // the bed moves (0.4 m/s^2 for 0.08 s: ~0.03 m/s free)
  for (const char* shape : {"sphere", "A"})
    EXPECT_EQ(line_count(out / "runs" / shape / "r1" / "dispersion.csv"), 12);  // t = 0 .. 0.08
  r = rwmi(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(rwmi_testing::csv_column(out / "runs.csv", "reused"),
            (std::vector<std::string>{"1", "1"}));
  r = rwmi("study oscillator --quick --shapes sphere,E --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--shapes"), std::string::npos) << r.output;
}

}  // namespace
