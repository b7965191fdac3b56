#pragma once
// Runs the built rwmi program (RWMI_BINARY) as a separate process in a folder and collects its
// exit code and its output (stdout and stderr together).
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace rwmi_testing {

struct ProcessResult {
  int exit_code = -1;
  std::string output;
};

inline ProcessResult run_rwmi(const std::string& arguments, const std::filesystem::path& cwd) {
  const std::string command =
      "cd '" + cwd.string() + "' && '" RWMI_BINARY "' " + arguments + " 2>&1";
  ProcessResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace rwmi_testing
