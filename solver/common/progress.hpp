#pragma once
// Progress line with step, simulated time, steps/s and ETA. On a terminal it redraws one line
// (carriage return); otherwise it prints a plain line at most every `plain_interval_s` seconds.
#include <cstdio>
#include <string>

#include "solver/common/timer.hpp"

namespace rwmi {

class ProgressReporter {
 public:
  ProgressReporter(long total_steps, double dt, std::FILE* stream = stderr,
                   double plain_interval_s = 10.0);
  // Forces terminal or plain mode (tests); by default detected with isatty().
  void set_terminal(bool terminal) { terminal_ = terminal; }
  void update(long step);  // call after `step` steps have completed
  void finish();
  double elapsed_seconds() const { return clock_.seconds(); }
  // The line that update() prints, exposed for tests.
  std::string format_line(long step, double elapsed_s) const;

 private:
  long total_steps_;
  double dt_;
  std::FILE* stream_;
  double plain_interval_s_;
  bool terminal_;
  double last_print_s_ = -1e300;
  Stopwatch clock_;
};

// "1h02m03s" style duration.
std::string format_duration(double seconds);

}  // namespace rwmi
