// rwmi: command-line front end. Subcommands register themselves from <name>_command.cpp.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "pipelines/rwmi/commands.hpp"
#include "solver/common/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"rwmi: random-walk metaball-imaging DEM-LBM solver for solute transport"};
  app.set_version_flag("--version", std::string("rwmi ") + RWMI_VERSION);
  app.require_subcommand(0, 1);
  rwmi::CommandStatus status;
  rwmi::register_commands(app, status);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : rwmi::kExitInput;
  }
  if (app.get_subcommands().empty()) {
    std::fputs(app.help().c_str(), stdout);
    return rwmi::kExitOk;
  }
  return status.exit_code;
}
