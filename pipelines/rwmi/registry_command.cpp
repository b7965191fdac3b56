// The list of rwmi's subcommands: one declaration and one call per subcommand (the function is
// defined in its <name>_command.cpp).
#include "pipelines/rwmi/commands.hpp"

namespace rwmi {

void register_run_command(CLI::App& app, CommandStatus& status);
void register_check_command(CLI::App& app, CommandStatus& status);
void register_shape_command(CLI::App& app, CommandStatus& status);
void register_image_command(CLI::App& app, CommandStatus& status);
void register_movie_command(CLI::App& app, CommandStatus& status);
void register_panel_command(CLI::App& app, CommandStatus& status);
void register_chart_command(CLI::App& app, CommandStatus& status);
void register_study_command(CLI::App& app, CommandStatus& status);

void register_commands(CLI::App& app, CommandStatus& status) {
  register_run_command(app, status);
  register_check_command(app, status);
  register_shape_command(app, status);
  register_image_command(app, status);
  register_movie_command(app, status);
  register_panel_command(app, status);
  register_chart_command(app, status);
  register_study_command(app, status);
}

}  // namespace rwmi
