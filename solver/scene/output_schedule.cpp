#include "solver/scene/output_schedule.hpp"

#include <cmath>

#include "solver/common/error.hpp"

namespace rwmi::scene {

OutputSchedule::OutputSchedule(long long total_steps, double dt, long long every_steps,
                               double every_time)
    : total_steps_(total_steps), dt_(dt), every_steps_(every_steps), every_time_(every_time) {}

long long OutputSchedule::interval_of(long long step) const {
  return static_cast<long long>(std::floor(static_cast<double>(step) * dt_ / every_time_ + 1e-9));
}

bool OutputSchedule::writes_at(long long step) const {
  if (step == 0 || step == total_steps_) return true;
  if (step < 0 || step > total_steps_) return false;
  if (every_steps_ > 0) return step % every_steps_ == 0;
  return interval_of(step) > interval_of(step - 1);
}

long long OutputSchedule::next_after(long long step) const {
  if (step >= total_steps_) return total_steps_;
  if (step < 0) return 0;
  long long next;
  if (every_steps_ > 0) {
    next = (step / every_steps_ + 1) * every_steps_;
  } else {
    // First step whose interval index exceeds the current one; start from the estimate and
    // correct for rounding.
    const long long k = interval_of(step) + 1;
    next = static_cast<long long>(std::ceil(static_cast<double>(k) * every_time_ / dt_)) - 1;
    if (next <= step) next = step + 1;
    while (next - 1 > step && interval_of(next - 1) >= k) --next;
    while (next < total_steps_ && interval_of(next) < k) ++next;
  }
  return next < total_steps_ ? next : total_steps_;
}

long long OutputSchedule::output_count() const {
  if (every_steps_ > 0) {
    const long long regular = total_steps_ / every_steps_ + 1;  // 0, N, 2N, ...
    return regular + (total_steps_ % every_steps_ != 0 ? 1 : 0);
  }
  // Each interval boundary crossed falls on its own step (every_time >= dt); the final step adds
  // one unless it is such a crossing itself.
  const long long crossings = interval_of(total_steps_);
  const bool final_is_crossing =
      total_steps_ > 0 && interval_of(total_steps_) > interval_of(total_steps_ - 1);
  return 1 + crossings + (final_is_crossing ? 0 : 1);
}

std::string OutputSchedule::describe() const {
  std::string text;
  if (every_steps_ > 0)
    text = "every " + std::to_string(every_steps_) + " steps (" +
           format_number(every_steps_ * dt_) + " s of simulated time)";
  else
    text = "every " + format_number(every_time_) +
           " s of simulated time (the first step at or "
           "after each multiple)";
  text += ", plus t = 0 and the final step: " + std::to_string(output_count()) + " outputs";
  int listed = 0;
  text += " at steps";
  for (long long s = 0; listed < 6; s = next_after(s)) {
    text += (listed ? ", " : " ") + std::to_string(s);
    ++listed;
    if (s == total_steps_) break;
  }
  if (output_count() > 6) text += ", ..., " + std::to_string(total_steps_);
  return text;
}

}  // namespace rwmi::scene
