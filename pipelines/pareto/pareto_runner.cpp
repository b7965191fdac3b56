// The study's runner: each setting in a child process; see pareto_runner.hpp.
#include "pipelines/pareto/pareto_runner.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"

extern char** environ;

namespace rwmi::pareto {
namespace {

constexpr const char* kResultMarker = "rwmi-pareto-result";

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A CSV- and line-safe text: commas become semicolons, tabs and line breaks spaces.
std::string one_cell(std::string text) {
  for (char& ch : text) {
    if (ch == ',') ch = ';';
    if (ch == '\t' || ch == '\n' || ch == '\r') ch = ' ';
  }
  return text;
}

RunStatus parse_status(const std::string& text, bool& ok) {
  ok = true;
  for (RunStatus s :
       {RunStatus::kOk, RunStatus::kUnstable, RunStatus::kFailed, RunStatus::kTimeout})
    if (to_string(s) == text) return s;
  ok = false;
  return RunStatus::kFailed;
}

// Reads the child's output until it closes the pipe or the deadline passes; false on timeout.
bool read_until_closed(int fd, Clock::time_point deadline, std::string& output) {
  char buffer[4096];
  for (;;) {
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(std::min(left * 1000.0 + 1, 60000.0)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;  // timed out this poll: the loop checks the deadline
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;
    output.append(buffer, static_cast<std::size_t>(n));
  }
}

// Starts argv with stdin from /dev/null and stdout + stderr on `write_fd`.
pid_t spawn_child(const std::vector<std::string>& argv, int write_fd) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, write_fd, 1);
  posix_spawn_file_actions_adddup2(&actions, write_fd, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

// The last non-empty line of `text` (why a child failed), at most 300 characters.
std::string last_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return one_cell(last.substr(0, 300));
}

// Splits the child's output into its result line (parsed into s) and the rest.
bool take_result(const std::string& output, Sample& s, std::string* rest) {
  std::istringstream in(output);
  bool found = false;
  for (std::string line; std::getline(in, line);) {
    if (!found && parse_result_line(line, s)) {
      found = true;
      continue;
    }
    if (rest) *rest += line + "\n";
  }
  return found;
}

// What the parent knows of a child that printed no result (or was killed).
void describe_failure(int status, bool timed_out, double limit, const std::string& rest,
                      Sample& s) {
  if (timed_out) {
    s.status = RunStatus::kTimeout;
    s.detail = "killed at the time limit of " + format_number(limit) + " s";
  } else if (WIFSIGNALED(status)) {
    s.status = RunStatus::kFailed;
    s.detail = "crashed: signal " + std::to_string(WTERMSIG(status)) + " (" +
               one_cell(strsignal(WTERMSIG(status))) + ")";
  } else {
    s.status = RunStatus::kFailed;
    s.detail = "exit code " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
               ", no result line";
  }
  const std::string why = last_line(rest);
  if (!why.empty()) s.detail += ": " + why;
  s.error = std::numeric_limits<double>::quiet_NaN();
}

// A run shorter than this is repeated (at most kMaxRepeats times in all, within about this
// much time) and timed by its fastest repeat: one run of a few milliseconds is mostly noise
// (thread start-up, page faults, the other processes of a shared machine).
constexpr double kRepeatBudget_s = 0.2;
constexpr int kMaxRepeats = 10;

double best_time_of_repeats(const Case& c, const Setting& setting, int threads, double first,
                            int& runs) {
  double best = first, spent = first;
  runs = 1;
  while (runs < kMaxRepeats && spent + best < kRepeatBudget_s) {
    const Clock::time_point start = Clock::now();
    c.run(setting, threads);
    const double t = seconds_since(start);
    best = std::min(best, t);
    spent += t;
    ++runs;
  }
  return best;
}

// A setting that ended without a measured error.
Sample unfinished(RunStatus status, double wall_time_s, const std::string& detail) {
  Sample s;
  s.status = status;
  s.wall_time_s = wall_time_s;
  s.error = std::numeric_limits<double>::quiet_NaN();
  s.detail = detail;
  return s;
}

}  // namespace

std::string to_string(Sweep sweep) {
  switch (sweep) {
    case Sweep::kTiny:
      return "tiny";
    case Sweep::kQuick:
      return "quick";
    default:
      return "full";
  }
}

Sweep parse_sweep(const std::string& key, const std::string& value) {
  for (Sweep s : {Sweep::kTiny, Sweep::kQuick, Sweep::kFull})
    if (to_string(s) == value) return s;
  throw InputError(key, value, "tiny, quick or full");
}

double default_time_limit(Sweep sweep) {
  return sweep == Sweep::kTiny ? 120.0 : sweep == Sweep::kQuick ? 300.0 : 3600.0;
}

std::string result_line(const Sample& s) {
  char numbers[128];
  std::snprintf(numbers, sizeof numbers, "%.9g\t%.9g\t%.6g", s.wall_time_s, s.error,
                s.peak_rss_mib);
  return std::string(kResultMarker) + "\t" + to_string(s.status) + "\t" + numbers + "\t" +
         one_cell(s.detail);
}

bool parse_result_line(const std::string& line, Sample& s) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, '\t');) fields.push_back(f);
  if (fields.size() < 5 || fields[0] != kResultMarker) return false;
  bool ok = false;
  const RunStatus status = parse_status(fields[1], ok);
  if (!ok) return false;
  char* end = nullptr;
  const double wall = std::strtod(fields[2].c_str(), &end),
               error = std::strtod(fields[3].c_str(), nullptr),
               rss = std::strtod(fields[4].c_str(), nullptr);
  if (end == fields[2].c_str()) return false;
  s.status = status;
  s.wall_time_s = wall;
  s.error = error;
  s.peak_rss_mib = rss;
  s.detail = fields.size() > 5 ? fields[5] : "";
  return true;
}

double own_peak_rss_mib() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::strtod(line.c_str() + 6, nullptr) / 1024.0;
  return 0.0;
}

int run_setting_here(const Case& c, Sweep sweep, std::size_t index, int threads) {
  const std::vector<Setting> settings = c.settings(sweep);
  if (index >= settings.size())
    throw InputError("--index", std::to_string(index),
                     "0 to " + std::to_string(settings.size() - 1) + " (the settings of " + c.name +
                         " in the " + to_string(sweep) + " sweep)");
  set_thread_count(threads);
  Sample s;
  const Clock::time_point start = Clock::now();
  try {
    const Outcome o = c.run(settings[index], threads);
    s.wall_time_s = seconds_since(start);
    int runs = 1;
    if (o.stable)
      s.wall_time_s = best_time_of_repeats(c, settings[index], threads, s.wall_time_s, runs);
    s.error = o.error;
    s.detail = o.detail;
    s.status = !o.stable                                ? RunStatus::kUnstable
               : std::isfinite(o.error) && o.error >= 0 ? RunStatus::kOk
                                                        : RunStatus::kFailed;
    if (o.stable && s.status == RunStatus::kFailed) s.detail = "error not a number; " + s.detail;
    if (runs > 1) s.detail += " (time: best of " + std::to_string(runs) + " runs)";
  } catch (const NumericalError& e) {
    s = unfinished(RunStatus::kUnstable, seconds_since(start), e.what());
  } catch (const InputError& e) {  // the solver's stability check refused the setting
    s = unfinished(RunStatus::kUnstable, seconds_since(start), std::string("refused: ") + e.what());
  } catch (const std::exception& e) {
    s = unfinished(RunStatus::kFailed, seconds_since(start), e.what());
  }
  s.peak_rss_mib = own_peak_rss_mib();
  std::fflush(stderr);
  std::printf("%s\n", result_line(s).c_str());
  std::fflush(stdout);
  return kExitOk;
}

std::filesystem::path own_executable() {
  // Executing the link itself runs the very binary this process runs, even if the file was
  // rebuilt or removed since (a readlink would name the new file, or "... (deleted)").
  const std::filesystem::path self = "/proc/self/exe";
  std::error_code ec;
  return std::filesystem::exists(self, ec) ? self : std::filesystem::path("rwmi");
}

Sample run_child_process(const std::vector<std::string>& argv, double time_limit_s,
                         std::string* output) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const Clock::time_point start = Clock::now();
  pid_t pid = -1;
  try {
    pid = spawn_child(argv, fds[1]);
  } catch (...) {
    close(fds[0]);
    close(fds[1]);
    throw;
  }
  close(fds[1]);
  std::string text;
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(time_limit_s));
  const bool timed_out = !read_until_closed(fds[0], deadline, text);
  if (timed_out) kill(pid, SIGKILL);
  close(fds[0]);
  int status = 0;
  rusage usage{};
  while (wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  Sample s;
  std::string rest;
  if (!take_result(text, s, &rest) || timed_out) {
    s.wall_time_s = seconds_since(start);
    describe_failure(status, timed_out, time_limit_s, rest, s);
    s.peak_rss_mib = usage.ru_maxrss / 1024.0;  // KiB on Linux; an upper bound (see header)
  }
  if (output) *output = rest;
  return s;
}

std::vector<Sample> run_study(const std::vector<Case>& cases, const StudyOptions& options,
                              const ProgressReport& progress) {
  std::vector<Sample> samples;
  for (const Case& c : cases) {
    const std::vector<Setting> settings = c.settings(options.sweep);
    for (std::size_t i = 0; i < settings.size(); ++i) {
      const std::vector<std::string> argv = {options.executable.string(),
                                             "study",
                                             "pareto-one",
                                             "--case",
                                             c.name,
                                             "--sweep",
                                             to_string(options.sweep),
                                             "--index",
                                             std::to_string(i),
                                             "--threads",
                                             std::to_string(options.threads)};
      Sample s = run_child_process(argv, options.time_limit_s);
      s.case_name = c.name;
      s.setting = settings[i].label;
      if (progress) progress(c, s, i, settings.size());
      samples.push_back(s);
    }
  }
  return samples;
}

std::vector<Case> select_cases(const std::vector<Case>& cases, const std::string& list) {
  std::string valid;
  for (const Case& c : cases) valid += (valid.empty() ? "" : ", ") + c.name;
  std::vector<std::string> names;
  std::istringstream in(list);
  for (std::string name; std::getline(in, name, ',');)
    if (!name.empty()) names.push_back(name);
  if (names.empty()) return cases;
  for (const std::string& name : names) {
    bool known = false;
    for (const Case& c : cases) known = known || c.name == name;
    if (!known) throw InputError("--cases", name, "comma-separated case names out of: " + valid);
  }
  std::vector<Case> chosen;
  for (const Case& c : cases)
    for (const std::string& name : names)
      if (c.name == name) {
        chosen.push_back(c);
        break;
      }
  return chosen;
}

}  // namespace rwmi::pareto
