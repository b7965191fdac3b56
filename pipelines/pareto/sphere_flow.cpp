#include "pipelines/pareto/sphere_flow.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rwmi::pareto {

long run_until_steady(CoupledSphere& s, const std::function<double(CoupledSphere&)>& monitor,
                      long interval, double rel_tol, long max_steps) {
  double previous = monitor(s), last_change = 0.0;
  int calm = 0;
  for (long done = 0; done < max_steps;) {
    for (long k = 0; k < interval; ++k) s.step();
    done += interval;
    const double value = monitor(s), change = value - previous;
    const double r = last_change != 0.0 ? std::abs(change / last_change) : 1.0;
    const double to_come = r < 1.0 ? std::abs(change) * r / (1.0 - r) : INFINITY;
    calm = to_come < rel_tol * std::abs(value) ? calm + 1 : 0;
    if (calm >= 2) return done;
    previous = value;
    last_change = change;
  }
  throw std::runtime_error("not steady after " + std::to_string(max_steps) + " steps");
}

}  // namespace rwmi::pareto
