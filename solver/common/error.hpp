#pragma once
// Error types with the exit codes of DESIGN.md: invalid input -> 2, numerical blow-up -> 3.
#include <stdexcept>
#include <string>

namespace rwmi {

enum ExitCode : int { kExitOk = 0, kExitInternal = 1, kExitInput = 2, kExitNumerical = 3 };

// Invalid input: names the key (a JSON path such as "solute.diffusion"), the offending value
// and what would be valid.
class InputError : public std::runtime_error {
 public:
  InputError(std::string key, std::string value, std::string valid);
  const std::string& key() const { return key_; }
  const std::string& value() const { return value_; }
  const std::string& valid() const { return valid_; }

 private:
  std::string key_, value_, valid_;
};

// Numerical blow-up detected at run time (NaN, negative density, Mach above a limit).
class NumericalError : public std::runtime_error {
 public:
  NumericalError(long step, std::string where, std::string what, std::string hint);
  long step() const { return step_; }

 private:
  long step_;
};

// An output file could not be written (unwritable folder, disk full). Names the file and the
// cause; exit_code() is kExitInput when the folder cannot be written at all (permission,
// read-only file system, not a folder) and kExitInternal otherwise (disk full, I/O error).
// Files written before stay intact: every output goes to a temporary name first.
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& path, const std::string& cause, int error_number);
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

// Formats a double the way error messages and logs show it (shortest round-trip form).
std::string format_number(double value);
// One double through a printf conversion ("%.3g", "%.6f"): table cells and labels.
std::string format_printf(const char* format, double value);

}  // namespace rwmi
