#include "pipelines/pareto/pareto_case.hpp"
namespace rwmi::pareto {
std::vector<Case> coupled_cases() {
  return {};
}
}  // namespace rwmi::pareto
