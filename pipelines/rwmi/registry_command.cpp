// The list of rwmi's subcommands. Add one line per subcommand here.
#include "pipelines/rwmi/commands.hpp"

namespace rwmi {

void register_commands(CLI::App& app, CommandStatus& status) {
  (void)app;
  (void)status;
}

}  // namespace rwmi
