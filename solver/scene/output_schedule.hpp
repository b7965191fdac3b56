#pragma once
// Which steps write output: every N steps, or the first step at or after each multiple of an
// interval of simulated time; always the initial state (step 0) and the final step.
#include <string>

namespace rwmi::scene {

class OutputSchedule {
 public:
  // Exactly one of every_steps > 0 or every_time > 0 [s].
  OutputSchedule(long long total_steps, double dt, long long every_steps, double every_time);

  bool writes_at(long long step) const;        // step in [0, total_steps]
  long long next_after(long long step) const;  // the first writing step > step (<= total)
  long long output_count() const;              // how many steps write (including 0 and the last)
  long long total_steps() const { return total_steps_; }
  std::string describe() const;  // "every 50 steps (0.01 s): 11 outputs at t = 0, ..."

 private:
  // Index of the time interval that step s lies in (floor(s dt / every_time), with a relative
  // tolerance so that t = k * every_time exactly counts as interval k).
  long long interval_of(long long step) const;

  long long total_steps_;
  double dt_;
  long long every_steps_;
  double every_time_;
};

}  // namespace rwmi::scene
