// `rwmi study pareto` end to end through the real executable (issue 15), on the LBM cases:
// every setting runs in its own child process, and the CSV it writes must carry the physics.
// Quick tier: the tiny sweep (seconds). Full tier (RWMI_PARETO_FULL_TIER): the --quick sweep.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "tests/support/csv_rows.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/unique_temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

using rwmi_testing::CsvRow;

const char* const kLbmCases = "lbm_taylor_green,lbm_poiseuille,lbm_cavity";

rwmi_testing::CommandResult rwmi(const std::string& arguments) {
  return rwmi_testing::run_command("'" RWMI_BINARY "' " + arguments);
}

// The rows of pareto.csv by "case/setting".
std::map<std::string, CsvRow> rows_by_setting(const fs::path& csv) {
  std::map<std::string, CsvRow> rows;
  for (const CsvRow& r : rwmi_testing::read_csv_rows(csv))
    rows[r.at("case") + "/" + r.at("setting")] = r;
  return rows;
}

double error_of(const std::map<std::string, CsvRow>& rows, const std::string& key) {
  const auto it = rows.find(key);
  if (it == rows.end()) {
    ADD_FAILURE() << "no row " << key;
    return NAN;
  }
  return std::stod(it->second.at("error"));
}

std::string first_line(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  return line;
}

fs::path run_study(const std::string& sweep_flag, const std::string& name) {
  const fs::path out = rwmi_testing::unique_temp_dir(name);
  const auto r = rwmi("study pareto " + sweep_flag + " --cases " + kLbmCases + " --out '" +
                      out.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(first_line(out / "pareto.csv").rfind("case,setting,wall_time_s,error,reference,", 0),
            0u);
  for (const char* c : {"lbm_taylor_green", "lbm_poiseuille", "lbm_cavity"}) {
    EXPECT_GT(fs::file_size(out / (std::string("pareto_") + c + ".png")), 0u) << c;
    std::ifstream md(out / "accuracy.md");
    std::stringstream text;
    text << md.rdbuf();
    EXPECT_NE(text.str().find(std::string("## ") + c), std::string::npos) << c;
  }
  return out;
}

#ifndef RWMI_PARETO_FULL_TIER

TEST(ParetoStudy, TinyLbmSweepCarriesThePhysics) {
  const fs::path out = run_study("--sweep tiny", "rwmi_pareto_tiny");
  const auto rows = rows_by_setting(out / "pareto.csv");
  ASSERT_EQ(rows.size(), 10u);
  for (const auto& [key, row] : rows) {
    EXPECT_EQ(row.at("status"), "ok") << key << ": " << row.at("detail");
    EXPECT_GT(std::stod(row.at("peak_rss_mib")), 0.0) << key;
  }
  // Taylor-Green, BGK at tau = 1: the decay rate's lattice error is O(k^2) (about 4.3x per
  // doubling of n; the U = 0.02 compressibility term is far below it at n <= 32). The finest
  // setting meets the Taylor-Green validation tolerance, 5e-3 (test_taylor_green.cpp).
  const std::string tg = "lbm_taylor_green/";
  const double tg8 = error_of(rows, tg + "n=8 double bgk tau=1"),
               tg16 = error_of(rows, tg + "n=16 double bgk tau=1"),
               tg32 = error_of(rows, tg + "n=32 double bgk tau=1");
  EXPECT_LT(tg32, 5e-3);
  for (double order : {std::log2(tg8 / tg16), std::log2(tg16 / tg32)}) {
    EXPECT_GT(order, 1.7);
    EXPECT_LT(order, 2.5);
  }
  // Poiseuille, BGK: the error against the exact parabola is the wall slip
  // |16 Lambda - 3| / (3 H^2), Lambda = (tau - 1/2)^2 (Ginzburg & d'Humieres 2003): exactly
  // second order, and equal to the law to round-off.
  const std::string p = "lbm_poiseuille/";
  for (int h : {4, 8, 16}) {
    const double slip = std::abs(16 * 0.09 - 3) / (3.0 * h * h);
    EXPECT_NEAR(error_of(rows, p + "H=" + std::to_string(h) + " double bgk tau=0.8"), slip,
                1e-9 * slip + 1e-12)
        << "H " << h;
  }
  EXPECT_LT(error_of(rows, p + "H=16 double bgk tau=0.8"), 2.5e-3);
  // float storage rounds populations to ~6e-8 of their size, far below the resolution error
  // at these coarse lattices: float and double errors agree to 1 %.
  EXPECT_NEAR(error_of(rows, tg + "n=8 float bgk tau=1"), tg8, 0.01 * tg8);
  const double p8 = error_of(rows, p + "H=8 double bgk tau=0.8");
  EXPECT_NEAR(error_of(rows, p + "H=8 float bgk tau=0.8"), p8, 0.01 * p8);
  // The cavity's finest tiny setting (48^2) against Ghia et al.: within the cavity validation's
  // 0.02 U (test_cavity.cpp: Ghia's own ~1e-3 plus O(dx^2, Ma^2) of the lattice; the quick
  // sweep measures 0.4-0.9 % from 32^2 to 128^2).
  EXPECT_LT(error_of(rows, "lbm_cavity/Re=100 n=48 double trt"), 0.02);
}

TEST(ParetoStudy, UnknownCaseIsAnInputError) {
  const auto r = rwmi("study pareto --tiny --cases lbm_taylor_green,no_such_case --out " +
                      rwmi_testing::unique_temp_dir("rwmi_pareto_bad").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--cases"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no_such_case"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("lbm_poiseuille"), std::string::npos) << r.output;  // a valid name
}

#else

// The --quick sweep (a few minutes): every setting finishes, each case has a setting within 1 %,
// TRT's Poiseuille profile is exact at every tau (Lambda = 3/16) and the finest cavity meets
// the validation line.
TEST(ParetoStudyFull, QuickLbmSweep) {
  const fs::path out = run_study("--quick", "rwmi_pareto_quick");
  const auto rows = rows_by_setting(out / "pareto.csv");
  std::map<std::string, double> best;
  for (const auto& [key, row] : rows) {
    EXPECT_EQ(row.at("status"), "ok") << key << ": " << row.at("detail");
    const std::string c = row.at("case");
    const double e = std::stod(row.at("error"));
    best[c] = best.count(c) ? std::min(best[c], e) : e;
  }
  ASSERT_EQ(best.size(), 3u);
  for (const auto& [c, e] : best) EXPECT_LT(e, 0.01) << c;
  for (const char* tau : {"0.6", "0.8", "1", "2"})
    EXPECT_LT(error_of(rows, std::string("lbm_poiseuille/H=8 double trt tau=") + tau), 1e-9);
  EXPECT_LT(error_of(rows, "lbm_cavity/Re=100 n=128 double trt"), 0.02);
}

// The --quick sweep of every case of every method (about 2 minutes on 2 threads): each case's
// best setting meets its validation bound -- 1 % for the LBM cases, the point source, the DEM
// pairs, the Zick & Homsy array and the Jeffery period (their tests' bounds at the finest
// quick setting), 8 % for the ten Cate experiment (the settling test's bound) -- and at most
// the one known coarse ten Cate setting (20 cells, dt factor 1) goes unstable.
TEST(ParetoStudyFull, QuickSweepOfEveryCase) {
  const fs::path out = rwmi_testing::unique_temp_dir("rwmi_pareto_all");
  const auto r = rwmi("study pareto --quick --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::map<std::string, double> best;
  int not_ok = 0;
  for (const auto& [key, row] : rows_by_setting(out / "pareto.csv")) {
    const std::string c = row.at("case");
    if (row.at("status") != "ok") {
      ++not_ok;
      EXPECT_EQ(c, "coupled_ten_cate") << key << ": " << row.at("detail");
      continue;
    }
    const double e = std::stod(row.at("error"));
    best[c] = best.count(c) ? std::min(best[c], e) : e;
  }
  EXPECT_LE(not_ok, 1);
  ASSERT_EQ(best.size(), 12u);  // 3 LBM, 2 walk, 4 DEM, 3 coupled
  for (const auto& [c, e] : best) EXPECT_LT(e, c == "coupled_ten_cate" ? 0.08 : 0.01) << c;
}

#endif

}  // namespace
