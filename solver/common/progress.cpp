#include "solver/common/progress.hpp"

#include <unistd.h>

#include <cmath>

namespace rwmi {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--";
  const long total = std::lround(seconds);
  const long h = total / 3600, m = (total / 60) % 60, s = total % 60;
  char buffer[48];
  if (h > 0)
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm%02lds", h, m, s);
  else if (m > 0)
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", m, s);
  else
    std::snprintf(buffer, sizeof buffer, "%.1fs", seconds);
  return buffer;
}

ProgressReporter::ProgressReporter(long total_steps, double dt, std::FILE* stream,
                                   double plain_interval_s)
    : total_steps_(total_steps),
      dt_(dt),
      stream_(stream),
      plain_interval_s_(plain_interval_s),
      terminal_(isatty(fileno(stream)) != 0) {}

std::string ProgressReporter::format_line(long step, double elapsed_s) const {
  const double rate = elapsed_s > 0 ? step / elapsed_s : 0.0;
  const double eta = rate > 0 ? (total_steps_ - step) / rate : NAN;
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "step %ld/%ld (%.0f%%)  t = %.4g s  %.1f steps/s  ETA %s",
                step, total_steps_, total_steps_ > 0 ? 100.0 * step / total_steps_ : 100.0,
                step * dt_, rate, format_duration(eta).c_str());
  return buffer;
}

void ProgressReporter::update(long step) {
  const double now = clock_.seconds();
  if (terminal_) {
    if (now - last_print_s_ < 0.2 && step < total_steps_) return;
    std::fprintf(stream_, "\r%s\033[K", format_line(step, now).c_str());
  } else {
    if (now - last_print_s_ < plain_interval_s_ && step < total_steps_) return;
    std::fprintf(stream_, "%s\n", format_line(step, now).c_str());
  }
  std::fflush(stream_);
  last_print_s_ = now;
}

void ProgressReporter::finish() {
  if (terminal_) std::fprintf(stream_, "\n");
  std::fflush(stream_);
}

}  // namespace rwmi
