#pragma once
// One case of `rwmi study pareto` (issue 15): a validated problem with a reference nobody here
// wrote (an analytic solution or a published table) and the settings that trade run time for
// error. The study runs each setting in a child process (its wall time at 2 threads and its
// peak resident memory are measured there) and writes pareto.csv, one log-log chart per case
// with the Pareto front and docs/accuracy.md (fastest setting within 1 % and within 5 %).
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace rwmi::pareto {

// How much of the sweep to run: kTiny in CI (seconds per case), kQuick for `--quick`
// (all cases together within 10 minutes on 2 threads), kFull in the full tier.
enum class Sweep { kTiny, kQuick, kFull };

// One point of a case's sweep.
struct Setting {
  // Unique within the case, readable, no commas or newlines: "n=32 double bgk tau=0.8".
  std::string label;
  // The swept parameters by name ("n" -> "32", "precision" -> "double"), in label order.
  std::vector<std::pair<std::string, std::string>> values;
};

// What one run of a setting measured.
struct Outcome {
  // Error against the reference as a fraction (0.01 = 1 %), >= 0; what it is: Case::error_measure.
  double error = std::numeric_limits<double>::quiet_NaN();
  // Optional detail for the CSV's last column ("K=4.292 ref=4.292"), no commas or newlines.
  std::string detail;
  // false: the setting went unstable (NaN, guard tripped); the error is then not a number.
  bool stable = true;
};

struct Case {
  std::string name;           // file-name safe id: "lbm_taylor_green"
  std::string title;          // chart title: "LBM Taylor-Green decay rate"
  std::string reference;      // "analytic exp(-2 nu k^2 t)", "Ghia et al. 1982 Table I"
  std::string error_measure;  // "|measured rate / (2 nu k^2) - 1|"
  std::function<std::vector<Setting>(Sweep)> settings;
  // Runs one setting with `threads` OpenMP threads; everything it does is timed. Throws only
  // on a programming error; an unstable setting returns stable = false.
  std::function<Outcome(const Setting&, int threads)> run;
};

// The cases of each method; each is defined in its own pareto_cases_<method>.cpp.
std::vector<Case> lbm_cases();
std::vector<Case> rwm_cases();
std::vector<Case> dem_cases();
std::vector<Case> coupled_cases();

// All cases in study order (pareto_registry.cpp).
std::vector<Case> all_cases();

}  // namespace rwmi::pareto
