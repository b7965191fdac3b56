// The study's cases in study order: each method's list, concatenated (pareto_case.hpp).
#include "pipelines/pareto/pareto_case.hpp"

namespace rwmi::pareto {

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (auto* method : {&lbm_cases, &rwm_cases, &dem_cases, &coupled_cases})
    for (auto& c : (*method)()) cases.push_back(std::move(c));
  return cases;
}

}  // namespace rwmi::pareto
