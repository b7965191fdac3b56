#pragma once
// Runs the study's settings, each in its own child process (issue 15): the parent re-executes
// the rwmi program itself (/proc/self/exe) as
//   rwmi study pareto-one --case NAME --sweep quick --index I --threads 2
// which runs that one setting, times Case::run with a steady clock and prints one result line
// on stdout (result_line). The parent reads the child's output through a pipe, kills it at the
// per-setting time limit (status timeout), and records a crash, an exception or a missing
// result line as failed and a blow-up as unstable, instead of stopping the study. Settings run
// one after another; the parent itself never starts an OpenMP thread.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "pipelines/pareto/pareto_case.hpp"
#include "pipelines/pareto/pareto_front.hpp"

namespace rwmi::pareto {

std::string to_string(Sweep sweep);
// "tiny", "quick" or "full"; anything else is an InputError naming `key`.
Sweep parse_sweep(const std::string& key, const std::string& value);

// --- child side ------------------------------------------------------------------------------

// The one line a child prints (no newline): a marker, then status, wall time [s], error, peak
// resident memory of the child's own address space [MiB] and the detail, tab-separated.
std::string result_line(const Sample& s);
// Reads a result line back into s (status, wall_time_s, error, peak_rss_mib, detail); false
// when `line` is not one.
bool parse_result_line(const std::string& line, Sample& s);

// Runs setting `index` of case `c` with `threads` OpenMP threads, timed, and prints its result
// line on stdout. A run shorter than 0.2 s is repeated (up to 10 runs within about 0.2 s) and
// timed by its fastest repeat, the error taken from the first run. A NumericalError or InputError
// of the run is an unstable result, any other exception a failed one. Returns the exit code of
// `rwmi study pareto-one` (0 when a result line was printed).
int run_setting_here(const Case& c, Sweep sweep, std::size_t index, int threads);

// Peak resident memory of this process since its exec (VmHWM), MiB; 0 when unknown.
double own_peak_rss_mib();

// --- parent side -----------------------------------------------------------------------------

// Runs `argv` (argv[0] is the program's path) as a child process with its stdout and stderr on
// one pipe, waits at most time_limit_s, and returns what it measured (case_name and setting
// left empty). peak_rss_mib: the child's own figure from its result line; without one (a crash,
// a timeout) wait4's ru_maxrss, which on Linux also counts the parent's peak at the spawn (the
// kernel carries it over the exec) and so is an upper bound. `output` (if given) receives the
// child's output except the result line.
Sample run_child_process(const std::vector<std::string>& argv, double time_limit_s,
                         std::string* output = nullptr);

// The running program: /proc/self/exe, which execs this very binary even when the file has
// been rebuilt since the study started.
std::filesystem::path own_executable();

struct StudyOptions {
  Sweep sweep = Sweep::kFull;
  int threads = 2;              // OpenMP threads of each child
  double time_limit_s = 600.0;  // per setting
  std::filesystem::path executable = own_executable();
};

// One line per finished setting (progress on stderr).
using ProgressReport =
    std::function<void(const Case&, const Sample&, std::size_t index, std::size_t settings)>;

// Runs every setting of every case in order, each as `executable study pareto-one ...`.
std::vector<Sample> run_study(const std::vector<Case>& cases, const StudyOptions& options,
                              const ProgressReport& progress = {});

// The cases named in `list` ("a,b,c"; empty: all of `cases`), in study order; an unknown name
// is an InputError naming --cases, the value and the valid names.
std::vector<Case> select_cases(const std::vector<Case>& cases, const std::string& list);

// The default per-setting time limit of a sweep [s].
double default_time_limit(Sweep sweep);

}  // namespace rwmi::pareto
