// Issue 15, "Skip what a scene doesn't need": every shipped scene (pipelines/scenes/*.json), run
// through the rwmi executable for a few steps, (1) runs only the stages it needs -- no fluid
// stage without lbm, no dem stage without particles, no solute stage without solute -- and
// (2) peaks at a resident size within 20 % of the memory estimate that `rwmi check` prints
// (solver/scene/module_plan.cpp). A shortened run reaches the peak of the full one: every
// array is allocated at the start and the first output step (step 0) writes and renders all
// outputs. Prints the per-stage table of docs/benchmarks.md.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/unique_temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ShippedScene {
  const char* name;
  const char* shortening;  // the --set that shortens it
};

json read_json(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in);
}

// The stages the summary reports with at least one call, "fluid,dem,..." order as listed.
bool ran(const json& summary, const std::string& stage) {
  for (const auto& s : summary.at("stages"))
    if (s.at("stage") == stage && s.at("calls").get<long long>() > 0) return true;
  return false;
}

void print_stage_row(const std::string& name, const json& summary) {
  const double steps = summary.at("steps").get<double>();
  std::string row = "| " + name + " | " + std::to_string(summary.at("steps").get<long long>());
  for (const char* stage : {"fluid", "moving boundary", "dem", "solute", "output", "render"}) {
    double seconds = 0.0;
    for (const auto& s : summary.at("stages"))
      if (s.at("stage") == stage) seconds = s.at("wall_time_s").get<double>();
    char cell[32];
    std::snprintf(cell, sizeof cell, " | %.3g", 1e3 * seconds / steps);
    row += seconds > 0 ? cell : " | -";
  }
  const auto& m = summary.at("memory");
  char tail[96];
  std::snprintf(tail, sizeof tail, " | %.0f | %.0f | %.2f |",
                m.at("estimate_bytes").get<double>() / 1048576.0,
                m.at("peak_resident_bytes").get<double>() / 1048576.0,
                m.at("peak_over_estimate").get<double>());
  std::printf("%s%s\n", row.c_str(), tail);
}

void check_scene(const ShippedScene& s) {
  SCOPED_TRACE(s.name);
  const fs::path scene_file = fs::path(RWMI_SOURCE_DIR) / "pipelines/scenes" / s.name;
  const fs::path out = rwmi_testing::unique_temp_dir("rwmi_memory_estimate");
  const std::string command = "'" RWMI_BINARY "' run '" + scene_file.string() + "' --set " +
                              s.shortening + " --threads 2 -q --out '" + out.string() + "'";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  const json summary = read_json(out / "summary.json");
  const json scene = read_json(scene_file);

  const bool lbm = scene.at("fluid").value("model", "") == "lbm";
  const bool bodies = scene.contains("particles");
  const bool solute = scene.contains("solute");
  EXPECT_EQ(ran(summary, "fluid"), lbm);
  EXPECT_EQ(ran(summary, "moving boundary"), lbm && bodies);
  EXPECT_EQ(ran(summary, "dem"), bodies);
  EXPECT_EQ(ran(summary, "solute"), solute);

  // The estimate is meant to size a machine for a run: within 20 % of the measured peak.
  const double ratio = summary.at("memory").at("peak_over_estimate").get<double>();
  EXPECT_GT(ratio, 0.8);
  EXPECT_LT(ratio, 1.2);
  print_stage_row(s.name, summary);
}

#ifdef RWMI_MEMORY_TIER_QUICK
// Every shipped scene but the §4 full-size case (its 2.6 million nodes take a minute to set up).
TEST(ShippedScenes, RunOnlyTheirStagesAndPeakWithinTwentyPercentOfTheEstimate) {
  for (const ShippedScene& s : {ShippedScene{"default.json", "numerics.end_time=0.02"},
                                {"dem_pour.json", "numerics.end_time=0.05"},
                                {"dem_pour_AD.json", "numerics.end_time=0.05"},
                                {"fluid_particle_settling.json", "numerics.end_time=0.02"},
                                {"lbm_channel_solute.json", "numerics.steps=50"},
                                {"paper_3_1_constant_flow.json", "numerics.end_time=0.01"},
                                {"paper_3_1_no_flow.json", "numerics.end_time=0.01"},
                                {"paper_3_2_A.json", "numerics.end_time=0.004"},
                                {"paper_3_2_B.json", "numerics.end_time=0.004"},
                                {"paper_3_2_C.json", "numerics.end_time=0.004"},
                                {"paper_3_2_sphere.json", "numerics.end_time=0.004"},
                                {"paper_4_oscillator_quick.json", "numerics.end_time=0.04"}})
    check_scene(s);
}
#else
TEST(ShippedScenes, PaperFourFullSizeRunsItsStagesAndPeaksWithinTwentyPercent) {
  check_scene({"paper_4_oscillator.json", "numerics.end_time=0.004"});
}
#endif

}  // namespace
