#pragma once
// Helpers for the random-walk, DEM and coupled cases of the pareto study: a sweep as the
// cartesian product of named parameter lists, and reading a setting's values back.
#include <string>
#include <utility>
#include <vector>

#include "pipelines/pareto/pareto_case.hpp"

namespace rwmi::pareto {

// One swept parameter: its name and the values it takes (as the label shows them). A
// value-only axis shows just the value in the label ("double", "bgk").
struct Axis {
  std::string name;
  std::vector<std::string> values;
  bool value_only = false;
};

// Every combination of the axes' values, the first axis slowest; label "n=32 double dt=1e-4".
std::vector<Setting> setting_grid(const std::vector<Axis>& axes);
// a followed by b: a sweep made of several grids.
std::vector<Setting> concat(std::vector<Setting> a, const std::vector<Setting>& b);

// The value of `key` in the setting; throws std::invalid_argument when it has none.
const std::string& setting_text(const Setting& s, const std::string& key);
double setting_number(const Setting& s, const std::string& key);

// The outcome of a signed relative error: its magnitude, stable unless it is not finite (a NaN
// from a run that went unstable).
Outcome outcome_of(double error, const std::string& detail);

}  // namespace rwmi::pareto
