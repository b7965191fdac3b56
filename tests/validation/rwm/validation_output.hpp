#pragma once
// Where validations write their small CSV and one-line summary: $RWMI_VALIDATION_OUT when set,
// else the working directory (ctest runs each test in its build directory).
#include <string>

namespace rwmi::validation {

std::string output_path(const std::string& file_name);

// Writes "<case>.summary.txt": one line "case=... tier=... N=... <key=value ...> wall_s=...",
// also printed to stdout.
void write_summary(const std::string& case_name, const std::string& fields);

}  // namespace rwmi::validation
