// The paper's §4 study, quick version, end to end (full tier: about 10 minutes on 2 cores):
// `rwmi study oscillator --quick` for all five shapes, the flat stone D included (it runs since
// the hydrodynamic force is averaged over two lattice steps, numerics.hydro_force_average;
// without it its stones spun up to 30 rad/s and the run stopped with exit 3 -- docs/paper_4.md).
// Checks the invariants of every run (solute ledger exact, DEM overlaps within the contact bound,
// fluid mass drift reported and small, the bed moving at the speed the forcing and drag allow)
// and that the analysis found a growing band with a fit range inside the run for every shape.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/csv_rows.hpp"
#include "tests/support/unique_temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

using rwmi_testing::CsvRow;

double number(const CsvRow& row, const std::string& key) {
  const auto it = row.find(key);
  if (it != row.end()) return std::stod(it->second);
  ADD_FAILURE() << "no column " << key;
  return 0.0;
}

TEST(OscillatorStudy, QuickStudyOfAllFiveShapes) {
  const fs::path out = rwmi_testing::unique_temp_dir("rwmi_oscillator_quick");
  const std::string command = "'" RWMI_BINARY
                              "' study oscillator --quick --shapes sphere,A,B,C,D -q --out '" +
                              out.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  const auto runs = rwmi_testing::read_csv_rows(out / "runs.csv");
  ASSERT_EQ(runs.size(), 5u);
  for (const auto& r : runs) {
    EXPECT_EQ(number(r, "ledger_balanced"), 1.0);
    // The contact bound of the scene check: m |a| / k_n <= R_s / 2 keeps overlaps below R_s.
    EXPECT_LT(number(r, "max_overlap_ratio"), 0.5);
    // The moving bodies' refill minus covered nodes: below 1 % of the fluid's mass.
    EXPECT_LT(number(r, "max_fluid_mass_change"), 1e-2);
    // Free-body peak a T / (2 pi) = 0.064 m/s; drag brings the bed to 0.03-0.04 m/s.
    EXPECT_GT(number(r, "peak_body_speed"), 0.02);
    EXPECT_LT(number(r, "peak_body_speed"), 0.064);
  }
  const auto table = rwmi_testing::read_csv_rows(out / "table1.csv");
  ASSERT_EQ(table.size(), 5u);
  for (const auto& r : table) {
    EXPECT_GT(number(r, "sigma2_slope"), 0.0);  // the band spreads
    EXPECT_GT(number(r, "D_alpha"), 0.0);
    EXPECT_GT(number(r, "fit_first_time"), 0.0);
    EXPECT_LE(number(r, "fit_last_time"), 5.0 + 1e-9);
    EXPECT_GE(number(r, "fit_points"), 5.0);
  }
  for (const char* f : {"spearman.csv", "spearman.png", "table1.md", "sigma_C.png", "sigma_D.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_TRUE(fs::exists(out / "runs" / "C" / "r1" / "snapshots" / "frames.csv"));
}

}  // namespace
