#pragma once
// What `rwmi study pareto` measured per setting, and its summary per case: the Pareto front
// (the samples that no other sample beats in both wall time and error) and the fastest
// setting within an error bound (1 % and 5 % in accuracy.md).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace rwmi::pareto {

// How a setting's child process ended.
enum class RunStatus {
  kOk,        // it printed its result: error and time are measurements
  kUnstable,  // the setting blew up (NaN, a guard, refused by the stability check)
  kFailed,    // the child crashed, threw or printed no result
  kTimeout,   // killed at the per-setting time limit
};
std::string to_string(RunStatus status);

struct Sample {
  std::string case_name, setting;
  RunStatus status = RunStatus::kFailed;
  double wall_time_s = 0.0;   // Case::run, steady clock, in the child
  double error = 0.0;         // fraction (0.01 = 1 %); a number only when status is kOk
  double peak_rss_mib = 0.0;  // the child's peak resident memory
  std::string detail;         // the case's detail, or why the setting did not finish
};

// Whether a sample counts in the front and the selections: a finished run with a finite error.
bool measured(const Sample& s);

// Errors that agree to 1 % (or differ by less than 1e-12, round-off) are equal for the front:
// a float run whose error matches the double one's to 1e-9 is not "more accurate" than it.
constexpr double kErrorResolution = 0.01, kErrorFloor = 1e-12;
// Whether `error` is below `reference` by more than that resolution.
bool clearly_below(double error, double reference);

// Indices of the measured samples on the Pareto front, by increasing wall time (and so by
// decreasing error). A sample is off the front when another one is no slower and not clearly
// less accurate (clearly_below) -- of equal times and errors the first one is kept.
std::vector<std::size_t> pareto_front(const std::vector<Sample>& samples);

// The fastest measured sample with error <= max_error (of equal times the more accurate one);
// none when no sample reaches it.
std::optional<std::size_t> fastest_within(const std::vector<Sample>& samples, double max_error);

}  // namespace rwmi::pareto
