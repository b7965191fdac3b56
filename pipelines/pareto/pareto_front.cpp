// Pareto front and error-bound selections of the study's samples; see pareto_front.hpp.
#include "pipelines/pareto/pareto_front.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rwmi::pareto {

std::string to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kUnstable:
      return "unstable";
    case RunStatus::kTimeout:
      return "timeout";
    default:
      return "failed";
  }
}

bool clearly_below(double error, double reference) {
  return error < reference * (1 - kErrorResolution) - kErrorFloor;
}

bool measured(const Sample& s) {
  return s.status == RunStatus::kOk && std::isfinite(s.error) && std::isfinite(s.wall_time_s);
}

std::vector<std::size_t> pareto_front(const std::vector<Sample>& samples) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (measured(samples[i])) order.push_back(i);
  // By time, then error, then input order: a sample is on the front exactly when its error is
  // clearly below that of every sample before it.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (samples[a].wall_time_s != samples[b].wall_time_s)
      return samples[a].wall_time_s < samples[b].wall_time_s;
    return samples[a].error < samples[b].error;
  });
  std::vector<std::size_t> front;
  for (std::size_t i : order)
    if (front.empty() || clearly_below(samples[i].error, samples[front.back()].error))
      front.push_back(i);
  return front;
}

std::optional<std::size_t> fastest_within(const std::vector<Sample>& samples, double max_error) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    if (!measured(s) || s.error > max_error) continue;
    if (!best || s.wall_time_s < samples[*best].wall_time_s ||
        (s.wall_time_s == samples[*best].wall_time_s && s.error < samples[*best].error))
      best = i;
  }
  return best;
}

}  // namespace rwmi::pareto
