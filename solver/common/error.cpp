#include "solver/common/error.hpp"

#include <cstdio>

namespace rwmi {

InputError::InputError(std::string key, std::string value, std::string valid)
    : std::runtime_error("invalid input at '" + key + "': value " + value + "; valid: " + valid),
      key_(std::move(key)),
      value_(std::move(value)),
      valid_(std::move(valid)) {}

NumericalError::NumericalError(long step, std::string where, std::string what, std::string hint)
    : std::runtime_error("numerical instability at step " + std::to_string(step) + " (" + where +
                         "): " + what + ". Hint: " + hint),
      step_(step) {}

std::string format_number(double value) {
  char buffer[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
    double parsed = 0;
    std::sscanf(buffer, "%lf", &parsed);
    if (parsed == value) break;
  }
  return buffer;
}

}  // namespace rwmi
