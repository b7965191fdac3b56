// The output schedule, the module plan and the time loop against the rwm kernels.
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataReader.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"
#include "solver/scene/module_plan.hpp"
#include "solver/scene/output_schedule.hpp"
#include "solver/scene/run.hpp"
#include "solver/scene/scene_parser.hpp"
#include "solver/scene/simulation.hpp"
#include "tests/support/unique_temp_dir.hpp"

using namespace rwmi;
using namespace rwmi::scene;
namespace fs = std::filesystem;

namespace {

std::vector<long long> writing_steps(const OutputSchedule& s) {
  std::vector<long long> steps;
  for (long long k = 0; k <= s.total_steps(); ++k)
    if (s.writes_at(k)) steps.push_back(k);
  return steps;
}

Scene small_scene(const std::string& extra_json = "{}") {
  nlohmann::json scene = nlohmann::json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.04, 0.02, 0.02], "dx": 1e-3},
    "fluid": {"model": "constant", "velocity": [1, 0, 0]},
    "solute": {"diffusion": 1e-3, "total_mass": 2e-6, "sources": [
      {"type": "point", "position": [0.01, 0.01, 0.01], "count": 2000}]},
    "output": {"every_steps": 10, "particles": {"subsample": 500}},
    "numerics": {"dt": 2e-4, "steps": 25}
  })");
  scene.merge_patch(nlohmann::json::parse(extra_json));
  return build_scene(scene, ".");
}

}  // namespace

TEST(OutputSchedule, EveryStepsIncludesStartAndFinal) {
  const OutputSchedule s(25, 0.1, 10, 0.0);
  EXPECT_EQ(writing_steps(s), (std::vector<long long>{0, 10, 20, 25}));
  EXPECT_EQ(s.output_count(), 4);
  EXPECT_EQ(s.next_after(0), 10);
  EXPECT_EQ(s.next_after(20), 25);
  const OutputSchedule exact(20, 0.1, 10, 0.0);
  EXPECT_EQ(writing_steps(exact), (std::vector<long long>{0, 10, 20}));
  EXPECT_EQ(exact.output_count(), 3);
}

TEST(OutputSchedule, EveryTimeTakesTheFirstStepAtOrAfterEachMultiple) {
  // dt = 2e-4 s, every 5e-4 s: multiples 5e-4, 1e-3, 1.5e-3 fall at t = 6e-4 (step 3),
  // 1e-3 (step 5, exact despite rounding), 1.6e-3 (step 8); 10 steps end at 2e-3 (step 10).
  const OutputSchedule s(10, 2e-4, 0, 5e-4);
  EXPECT_EQ(writing_steps(s), (std::vector<long long>{0, 3, 5, 8, 10}));
  EXPECT_EQ(s.output_count(), 5);
  // The default scene: 500 steps of 2e-4 s, every 1e-2 s = every 50 steps exactly.
  const OutputSchedule d(500, 2e-4, 0, 1e-2);
  EXPECT_EQ(d.output_count(), 11);
  for (long long k = 0; k <= 500; ++k) EXPECT_EQ(d.writes_at(k), k % 50 == 0) << k;
  long long count = 0;
  for (long long k = 0;; k = d.next_after(k)) {
    EXPECT_TRUE(d.writes_at(k));
    ++count;
    if (k == 500) break;
  }
  EXPECT_EQ(count, d.output_count());
}

TEST(ModulePlan, PrescribedFlowRunsOnlyRwm) {
  const Scene scene = small_scene();
  const ModulePlan plan = make_plan(scene);
  EXPECT_TRUE(plan.rwm);
  EXPECT_FALSE(plan.lbm);
  EXPECT_FALSE(plan.dem);
  EXPECT_TRUE(plan.bin_concentration);
  // 2000 particles x 32 B is the first memory item.
  ASSERT_FALSE(plan.memory.empty());
  EXPECT_DOUBLE_EQ(plan.memory[0].second, 2000 * 32.0);
  const std::string text = describe_plan(scene, plan);
  EXPECT_NE(text.find("25 steps"), std::string::npos) << text;
  EXPECT_NE(text.find("4 outputs"), std::string::npos) << text;
  EXPECT_NE(text.find("lbm off"), std::string::npos) << text;
  EXPECT_NE(text.find("1 lattice velocity = 5 m/s"), std::string::npos) << text;

  const Scene no_solute = build_scene(nlohmann::json::parse(R"({
    "domain": {"min": [0, 0, 0], "max": [0.01, 0.01, 0.01], "dx": 1e-3},
    "numerics": {"dt": 1e-3, "steps": 3}})"),
                                      ".");
  const ModulePlan idle = make_plan(no_solute);
  EXPECT_FALSE(idle.rwm);
  EXPECT_FALSE(idle.bin_concentration);
}

TEST(Simulation, ConservesMassAndMovesTheMeanWithTheFlow) {
  // Constant flow u = 1 m/s along x for 25 steps of 2e-4 s: the mean x moves by u t = 5 mm
  // (no wrap: the source is at 10 mm in a 40 mm box and sigma = sqrt(2 D t) = 3.2 mm). The
  // sample mean of 2000 particles has a standard error sigma / sqrt(2000) = 0.07 mm; 5 standard
  // errors = 0.36 mm is the tolerance.
  const Scene scene = small_scene();
  Simulation sim(scene);
  for (int k = 0; k < 25; ++k) sim.advance();
  sim.check_state();
  const auto& p = sim.solutes();
  const double mean_x = std::accumulate(p.x.begin(), p.x.end(), 0.0) / p.size();
  EXPECT_NEAR(mean_x, 0.015, 0.36e-3);
  // Eq. 16: the binned concentration integrates to the total mass exactly (up to rounding).
  const auto& c = sim.concentration();
  const double mass = std::accumulate(c.begin(), c.end(), 0.0) * 1e-9;
  EXPECT_NEAR(mass, 2e-6, 1e-18);
  EXPECT_EQ(sim.ledger().present, 2000u);
  EXPECT_TRUE(sim.ledger().balanced());
}

TEST(Simulation, OpenFacesAreCountedInTheLedger) {
  // A fast flow through open x faces carries every particle out within 25 steps (u dt = 2 mm
  // per step, 50 mm in total > the 30 mm to the x+ face); the ledger must balance exactly.
  const Scene scene = small_scene(
      R"({"fluid": {"velocity": [10, 0, 0]}, "domain": {"boundaries": {"x": "open"}}})");
  Simulation sim(scene);
  for (int k = 0; k < 25; ++k) sim.advance();
  sim.check_state();
  EXPECT_EQ(sim.ledger().present, 0u);
  EXPECT_EQ(sim.ledger().left[kXPlus], 2000u);
}

TEST(RunScene, WritesTheScheduledSeries) {
  const fs::path dir = rwmi_testing::unique_temp_dir("rwmi_test_run_scene");
  RunOptions options;
  options.out_dir = dir;
  options.log = nullptr;
  options.threads = 1;
  const RunSummary summary = run_scene(small_scene(), options);
  EXPECT_EQ(summary.steps, 25);
  EXPECT_EQ(summary.outputs, 4);
  EXPECT_DOUBLE_EQ(summary.solute_steps, 25 * 2000.0);
  for (const char* name :
       {"fields.pvd", "solute.pvd", "scene.json", "summary.json", "fields_000000.vti",
        "fields_000010.vti", "fields_000020.vti", "fields_000025.vti", "solute_000025.vtp"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos);

  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName((dir / "fields_000025.vti").c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  EXPECT_NEAR(image->GetFieldData()->GetArray("TimeValue")->GetComponent(0, 0), 25 * 2e-4, 1e-15);
  vtkDataArray* c = image->GetPointData()->GetArray("concentration");
  ASSERT_NE(c, nullptr);
  double mass = 0;
  for (vtkIdType n = 0; n < c->GetNumberOfTuples(); ++n) mass += c->GetComponent(n, 0);
  EXPECT_NEAR(mass * 1e-9, 2e-6, 2e-6 * 1e-6);  // float32 sum: 1e-6 relative
  vtkDataArray* u = image->GetPointData()->GetVectors();
  ASSERT_NE(u, nullptr);
  EXPECT_EQ(u->GetComponent(17, 0), 1.0);
}

namespace {

// Records what the time loop shows an observer: the steps, and the solute mass the wrapped
// concentration holds (Eq. 16: sum C dx^3 = N m_s, exactly, on every observed step).
class RecordingObserver final : public Observer {
 public:
  explicit RecordingObserver(long long every) : every_(every) {}
  const char* stage_name() const override { return "recorder"; }
  void start(const StepView& view) override { started_at_ = view.step(); }
  bool due(long long step) const override { return step % every_ == 0; }
  void observe(const StepView& view) override {
    steps.push_back(view.step());
    const double dv = std::pow(view.grid().dx, 3);
    const auto& c = view.concentration();
    masses.push_back(std::accumulate(c.begin(), c.end(), 0.0) * dv);
    solute_counts.push_back(view.solutes().size());
  }
  void finish(RunSummary& summary) override { summary.frames += 1000; }

  long long started_at_ = -1;
  std::vector<long long> steps;
  std::vector<double> masses;
  std::vector<std::size_t> solute_counts;

 private:
  long long every_;
};

}  // namespace

TEST(RunScene, CallsObserversOnTheirStepsWithViewsOfTheSolver) {
  const fs::path dir = rwmi_testing::unique_temp_dir("rwmi_test_run_observer");
  RunOptions options;
  options.out_dir = dir;
  options.log = nullptr;
  RecordingObserver recorder(5);
  const RunSummary summary = run_scene(small_scene(), options, {&recorder});
  EXPECT_EQ(recorder.started_at_, 0);
  EXPECT_EQ(recorder.steps, (std::vector<long long>{0, 5, 10, 15, 20, 25}));
  for (std::size_t k = 0; k < recorder.masses.size(); ++k) {
    EXPECT_NEAR(recorder.masses[k], 2e-6, 2e-6 * 1e-12) << "step " << recorder.steps[k];
    EXPECT_EQ(recorder.solute_counts[k], 2000u);
  }
  EXPECT_EQ(summary.frames, 1000);  // finish() ran once
}

TEST(RunScene, TimesEachStageIntoOneTable) {
  RunOptions options;
  options.out_dir = rwmi_testing::unique_temp_dir("rwmi_test_run_stages");
  options.log = nullptr;
  RecordingObserver recorder(10);
  const RunSummary summary = run_scene(small_scene(), options, {&recorder});
  // A prescribed flow, no bodies: no fluid or dem stage; solute every step; output on the 4
  // scheduled steps; the observer on its own 3 steps (0, 10, 20).
  std::vector<std::string> names;
  for (const auto& row : summary.stages.rows()) names.push_back(row.name);
  EXPECT_EQ(names, (std::vector<std::string>{"solute", "output", "recorder"}));
  EXPECT_EQ(summary.stages.rows()[0].calls, 25);
  EXPECT_EQ(summary.stages.rows()[1].calls, 4);
  EXPECT_EQ(summary.stages.rows()[2].calls, 3);  // finish() adds time, not a call
  EXPECT_LE(summary.stages.total_seconds(), summary.wall_s);
  const nlohmann::json j = summary.to_json();
  ASSERT_EQ(j.at("stages").size(), 3u);
  EXPECT_EQ(j.at("stages")[0].at("stage"), "solute");
  EXPECT_EQ(j.at("stages")[0].at("calls"), 25);
}

TEST(RunScene, LeavesTheThreadCountAsItFoundIt) {
  set_thread_count(3);
  RunOptions options;
  options.out_dir = rwmi_testing::unique_temp_dir("rwmi_test_run_threads");
  options.log = nullptr;
  options.threads = 1;
  const RunSummary summary = run_scene(small_scene(), options);
  EXPECT_EQ(summary.threads, 1);
  EXPECT_EQ(thread_count(), 3);
  set_thread_count(0);
}
