#include "pipelines/pareto/pareto_setting_grid.hpp"

#include <cmath>
#include <stdexcept>

namespace rwmi::pareto {

std::vector<Setting> setting_grid(const std::vector<Axis>& axes) {
  std::vector<Setting> out(1);
  for (const Axis& axis : axes) {
    std::vector<Setting> next;
    for (const Setting& s : out)
      for (const std::string& v : axis.values) {
        Setting t = s;
        t.label += (t.label.empty() ? "" : " ") + (axis.value_only ? v : axis.name + "=" + v);
        t.values.emplace_back(axis.name, v);
        next.push_back(std::move(t));
      }
    out = std::move(next);
  }
  return out;
}

std::vector<Setting> concat(std::vector<Setting> a, const std::vector<Setting>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

const std::string& setting_text(const Setting& s, const std::string& key) {
  for (const auto& kv : s.values)
    if (kv.first == key) return kv.second;
  throw std::invalid_argument("setting '" + s.label + "' has no value '" + key + "'");
}

double setting_number(const Setting& s, const std::string& key) {
  return std::stod(setting_text(s, key));
}

Outcome outcome_of(double error, const std::string& detail) {
  Outcome o;
  o.stable = std::isfinite(error);
  o.error = o.stable ? std::abs(error) : std::numeric_limits<double>::quiet_NaN();
  o.detail = detail;
  return o;
}

}  // namespace rwmi::pareto
