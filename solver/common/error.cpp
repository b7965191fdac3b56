#include "solver/common/error.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace rwmi {

namespace {

// Input can be hostile (a 1 MB string, a 65 000-level key path): a message quotes at most
// `max_chars` of each part.
std::string cut(std::string text, std::size_t max_chars) {
  if (text.size() <= max_chars) return text;
  const std::size_t length = text.size();
  text.resize(max_chars - 3);
  return text + "... (" + std::to_string(length) + " characters)";
}

}  // namespace

InputError::InputError(std::string key, std::string value, std::string valid)
    : std::runtime_error("invalid input at '" + cut(key, 240) + "': value " + cut(value, 300) +
                         "; valid: " + cut(valid, 1200)),
      key_(cut(std::move(key), 240)),
      value_(cut(std::move(value), 300)),
      valid_(cut(std::move(valid), 1200)) {}

namespace {

int output_exit_code(int error_number) {
  return error_number == EACCES || error_number == EPERM || error_number == EROFS ||
                 error_number == ENOTDIR || error_number == ENOENT
             ? kExitInput
             : kExitInternal;
}

std::string output_cause(const std::string& cause, int error_number) {
  if (error_number == 0) return cause;
  return cause + " (" + std::strerror(error_number) + ")";
}

}  // namespace

OutputError::OutputError(const std::string& path, const std::string& cause, int error_number)
    : std::runtime_error("cannot write '" + cut(path, 300) +
                         "': " + output_cause(cause, error_number) +
                         "; the files written before are intact"),
      exit_code_(output_exit_code(error_number)) {}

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

std::string format_printf(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

}  // namespace rwmi
