// The Pareto study's library (pipelines/pareto, issue 15) on hand-made input: the front and the
// 1 % / 5 % selections, the CSV header and rows, the child protocol (a result line round trip,
// a setting run in-process), and the runner's handling of a child that crashes, exits without
// a result or runs past its time limit (spawned as /bin/sh).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pipelines/pareto/pareto_files.hpp"
#include "pipelines/pareto/pareto_front.hpp"
#include "pipelines/pareto/pareto_runner.hpp"
#include "solver/common/error.hpp"
#include "tests/support/unique_temp_dir.hpp"

namespace rwmi::pareto {
namespace {

namespace fs = std::filesystem;

Sample sample(const std::string& setting, double time, double error,
              RunStatus status = RunStatus::kOk) {
  Sample s;
  s.case_name = "demo";
  s.setting = setting;
  s.wall_time_s = time;
  s.error = error;
  s.status = status;
  s.peak_rss_mib = 10;
  return s;
}

// A: fast and coarse; B: the best at 2 s; C, D: beaten by B; E: slow and accurate; A2: an exact
// tie with A; F, G: not measured (they would beat everything if they counted).
std::vector<Sample> hand_made() {
  return {sample("A", 1.0, 0.10),
          sample("C", 3.0, 0.06),
          sample("B", 2.0, 0.05),
          sample("D", 2.0, 0.08),
          sample("E", 4.0, 0.01),
          sample("A2", 1.0, 0.10),
          sample("F", 0.5, NAN, RunStatus::kUnstable),
          sample("G", 0.1, 0.0, RunStatus::kFailed)};
}

TEST(ParetoFront, KeepsTheSamplesNoOtherBeatsInTimeAndError) {
  const std::vector<Sample> s = hand_made();
  std::vector<std::string> front;
  for (std::size_t i : pareto_front(s)) front.push_back(s[i].setting);
  EXPECT_EQ(front, (std::vector<std::string>{"A", "B", "E"}));
  // An error that agrees to within 1 % (a float run against its double twin) is not better.
  const std::vector<Sample> twins = {sample("double", 1.0, 0.0500), sample("float", 2.0, 0.0499),
                                     sample("finer", 3.0, 0.0400)};
  EXPECT_EQ(pareto_front(twins), (std::vector<std::size_t>{0, 2}));
}

TEST(ParetoFront, FastestWithinOneAndFivePercent) {
  const std::vector<Sample> s = hand_made();
  const auto within5 = fastest_within(s, 0.05), within1 = fastest_within(s, 0.01);
  ASSERT_TRUE(within5 && within1);
  EXPECT_EQ(s[*within5].setting, "B");  // 0.05 <= 5 %: the bound is inclusive
  EXPECT_EQ(s[*within1].setting, "E");
  EXPECT_FALSE(fastest_within(s, 0.005));  // none
  EXPECT_TRUE(pareto_front({}).empty());
}

TEST(ParetoFiles, CsvHeaderRowsAndFrontFlags) {
  EXPECT_EQ(pareto_csv_header().rfind("case,setting,wall_time_s,error,reference,", 0), 0u);
  Case c;
  c.name = "demo";
  c.reference = "Ghia, Ghia & Shin";  // a comma: cells must not split
  c.error_measure = "max |e|";
  std::vector<Sample> s = hand_made();
  s[0].detail = "a,b";
  std::istringstream in(pareto_csv({c}, s));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, pareto_csv_header());
  const auto columns = std::count(line.begin(), line.end(), ',');
  int rows = 0, on_front = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << line;
    on_front += line.find(",ok,1,") != std::string::npos;
  }
  EXPECT_EQ(rows, 8);
  EXPECT_EQ(on_front, 3);
}

TEST(ParetoFiles, AccuracyPageAndChartsAreWritten) {
  const fs::path out = rwmi_testing::unique_temp_dir("rwmi_pareto_files");
  Case c;
  c.name = "demo";
  c.title = "Demo case";
  c.reference = "analytic";
  c.error_measure = "|e|";
  StudyDescription how{"rwmi study pareto --sweep tiny", "tiny", 2, 1.0};
  std::vector<Sample> coarse = {sample("only", 1.0, 0.2)};
  write_study_files(out, {c}, hand_made(), how);
  for (const char* f : {"pareto.csv", "accuracy.md", "pareto_demo.png"})
    EXPECT_GT(fs::file_size(out / f), 0u) << f;
  for (const auto& entry : fs::directory_iterator(out))  // no temporary left behind
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos);
  const std::string md = accuracy_markdown({c}, coarse, how);
  EXPECT_NE(md.find("| 1 % | none |"), std::string::npos) << md;
  EXPECT_NE(md.find("reference: analytic"), std::string::npos);
}

TEST(ParetoRunner, ResultLineRoundTrip) {
  Sample s = sample("x", 0.125, 0.0314);
  s.peak_rss_mib = 42.5;
  s.detail = "K=4.2, ref=4.3";
  Sample back;
  ASSERT_TRUE(parse_result_line(result_line(s), back));
  EXPECT_EQ(back.status, RunStatus::kOk);
  EXPECT_DOUBLE_EQ(back.wall_time_s, 0.125);
  EXPECT_DOUBLE_EQ(back.error, 0.0314);
  EXPECT_DOUBLE_EQ(back.peak_rss_mib, 42.5);
  EXPECT_EQ(back.detail, "K=4.2; ref=4.3");
  EXPECT_FALSE(parse_result_line("warning: something else", back));
}

Case scripted_case(std::function<Outcome(const Setting&, int)> run) {
  Case c;
  c.name = "scripted";
  c.settings = [](Sweep) { return std::vector<Setting>{{"only", {}}}; };
  c.run = std::move(run);
  return c;
}

Sample run_in_process(const Case& c) {
  testing::internal::CaptureStdout();
  const int code = run_setting_here(c, Sweep::kTiny, 0, 1);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(code, 0);
  Sample s;
  EXPECT_TRUE(parse_result_line(out.substr(0, out.find('\n')), s)) << out;
  return s;
}

TEST(ParetoRunner, OneSettingInProcessReportsOutcomeOrBlowUp) {
  int calls = 0;
  const Sample ok = run_in_process(scripted_case([&calls](const Setting&, int) {
    ++calls;
    Outcome o;
    o.error = 0.02;
    return o;
  }));
  EXPECT_EQ(ok.status, RunStatus::kOk);
  EXPECT_DOUBLE_EQ(ok.error, 0.02);
  // A run of microseconds is repeated and timed by its fastest repeat.
  EXPECT_EQ(calls, 10);
  EXPECT_NE(ok.detail.find("best of 10 runs"), std::string::npos) << ok.detail;
  EXPECT_GT(ok.peak_rss_mib, 0.0);
  const Sample blown = run_in_process(scripted_case([](const Setting&, int) -> Outcome {
    throw NumericalError(7, "node 3", "density NaN", "lower the velocity");
  }));
  EXPECT_EQ(blown.status, RunStatus::kUnstable);
  EXPECT_NE(blown.detail.find("step 7"), std::string::npos);
  const Sample bug = run_in_process(
      scripted_case([](const Setting&, int) -> Outcome { throw std::logic_error("oops"); }));
  EXPECT_EQ(bug.status, RunStatus::kFailed);
  EXPECT_THROW(run_setting_here(scripted_case({}), Sweep::kTiny, 1, 1), InputError);
}

TEST(ParetoRunner, ReadsTheResultLineOfAChild) {
  std::string rest;
  const Sample s = run_child_process(
      {"/bin/sh", "-c",
       "echo 'warning: noise'; printf 'rwmi-pareto-result\\tok\\t0.5\\t0.01\\t12\\tfine\\n'"},
      30.0, &rest);
  EXPECT_EQ(s.status, RunStatus::kOk);
  EXPECT_DOUBLE_EQ(s.wall_time_s, 0.5);
  EXPECT_DOUBLE_EQ(s.error, 0.01);
  EXPECT_EQ(s.detail, "fine");
  EXPECT_EQ(rest, "warning: noise\n");
}

TEST(ParetoRunner, ACrashIsRecordedAsFailed) {
  const Sample s = run_child_process({"/bin/sh", "-c", "echo dying; kill -SEGV $$"}, 30.0);
  EXPECT_EQ(s.status, RunStatus::kFailed);
  EXPECT_NE(s.detail.find("signal 11"), std::string::npos) << s.detail;
  EXPECT_NE(s.detail.find("dying"), std::string::npos) << s.detail;
  EXPECT_TRUE(std::isnan(s.error));
  const Sample quiet = run_child_process({"/bin/sh", "-c", "echo bad input >&2; exit 2"}, 30.0);
  EXPECT_EQ(quiet.status, RunStatus::kFailed);
  EXPECT_NE(quiet.detail.find("exit code 2"), std::string::npos) << quiet.detail;
  EXPECT_NE(quiet.detail.find("bad input"), std::string::npos) << quiet.detail;
  EXPECT_GT(quiet.peak_rss_mib, 0.0);  // from wait4's rusage
}

TEST(ParetoRunner, AChildPastItsTimeLimitIsKilled) {
  const auto start = std::chrono::steady_clock::now();
  const Sample s = run_child_process({"/bin/sh", "-c", "echo started; sleep 30"}, 0.5);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(s.status, RunStatus::kTimeout);
  EXPECT_GE(s.wall_time_s, 0.5);
  // Killed, not waited for: well under the child's 30 s (generous for a loaded machine).
  EXPECT_LT(waited, 20.0);
  EXPECT_NE(s.detail.find("time limit"), std::string::npos) << s.detail;
}

TEST(ParetoRunner, UnknownCaseNamesAreAnInputErrorNamingTheValidOnes) {
  Case a, b;
  a.name = "first";
  b.name = "second";
  EXPECT_EQ(select_cases({a, b}, "").size(), 2u);
  const auto chosen = select_cases({a, b}, "second,first");
  ASSERT_EQ(chosen.size(), 2u);
  EXPECT_EQ(chosen[0].name, "first");  // study order
  try {
    select_cases({a, b}, "first,third");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "--cases");
    EXPECT_EQ(e.value(), "third");
    EXPECT_NE(e.valid().find("first, second"), std::string::npos);
  }
  EXPECT_THROW(parse_sweep("--sweep", "huge"), InputError);
  EXPECT_EQ(parse_sweep("--sweep", "quick"), Sweep::kQuick);
}

}  // namespace
}  // namespace rwmi::pareto
