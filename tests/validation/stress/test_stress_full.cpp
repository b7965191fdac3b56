// Stability stress, full tier: the whole sweep of `rwmi study stress` (docs/stress.md). Every
// physics check of each part holds (the DEM stays stable up to dt = dt_crit in binary
// collisions and resting packs of spheres and stone D; the walk's ledger is exact and no solute
// ends in a body at any step length) and every file is written.
#include <gtest/gtest.h>

#include <filesystem>

#include "pipelines/stress/dem_stress.hpp"
#include "pipelines/stress/walk_stress.hpp"
#include "tests/support/unique_temp_dir.hpp"

namespace rwmi::stress {
namespace {

void expect_report(const StressReport& r) {
  EXPECT_TRUE(r.passed) << r.markdown;
  EXPECT_FALSE(r.files.empty());
  for (const auto& f : r.files) EXPECT_GT(std::filesystem::file_size(f), 0u) << f;
}

TEST(StressFull, DemSweep) {
  expect_report(run_dem_stress(Sweep::kFull, rwmi_testing::unique_temp_dir("rwmi_stress_dem")));
}

TEST(StressFull, WalkSweep) {
  expect_report(run_walk_stress(Sweep::kFull, rwmi_testing::unique_temp_dir("rwmi_stress_walk")));
}

}  // namespace
}  // namespace rwmi::stress
