#pragma once
// Runs the built rwmi program (RWMI_BINARY) as a separate process in a folder and collects its
// exit code and its output (stdout and stderr together).
#include <filesystem>
#include <string>

#include "tests/support/run_command.hpp"

namespace rwmi_testing {

using ProcessResult = CommandResult;

inline ProcessResult run_rwmi(const std::string& arguments, const std::filesystem::path& cwd) {
  return run_command("cd '" + cwd.string() + "' && '" RWMI_BINARY "' " + arguments);
}

}  // namespace rwmi_testing
