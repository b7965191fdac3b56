#include "tests/validation/rwm/validation_output.hpp"

#include <cstdlib>
#include <fstream>
#include <iostream>

namespace rwmi::validation {

std::string output_path(const std::string& file_name) {
  const char* dir = std::getenv("RWMI_VALIDATION_OUT");
  if (dir == nullptr || *dir == '\0') return file_name;
  std::string d(dir);
  if (d.back() != '/') d += '/';
  return d + file_name;
}

void write_summary(const std::string& case_name, const std::string& fields) {
  const std::string line = "case=" + case_name + " " + fields;
  std::ofstream(output_path(case_name + ".summary.txt")) << line << '\n';
  std::cout << line << '\n';
}

}  // namespace rwmi::validation
