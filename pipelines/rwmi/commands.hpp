#pragma once
// Registration of rwmi's subcommands. Each register_* function (defined in its own
// <name>_command.cpp) adds a subcommand to the app; its callback runs the command, catches
// rwmi::InputError / rwmi::NumericalError, prints one clear message and stores the exit code
// (DESIGN.md: 2 for invalid input, 3 for numerical blow-up) in `status`.
#include <CLI/CLI.hpp>

#include "solver/common/error.hpp"

namespace rwmi {

struct CommandStatus {
  int exit_code = kExitOk;
};

// Runs `body` and maps rwmi's exceptions to exit codes with one message on stderr.
template <class Body>
void run_reporting_errors(CommandStatus& status, Body&& body) {
  try {
    status.exit_code = body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "rwmi: error: %s\n", e.what());
    status.exit_code = kExitInput;
  } catch (const NumericalError& e) {
    std::fprintf(stderr, "rwmi: error: %s\n", e.what());
    status.exit_code = kExitNumerical;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "rwmi: error: %s\n", e.what());
    status.exit_code = e.exit_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rwmi: internal error: %s\n", e.what());
    status.exit_code = kExitInternal;
  }
}

void register_commands(CLI::App& app, CommandStatus& status);
// `rwmi study pareto` and its hidden child `rwmi study pareto-one` (study_pareto_command.cpp).
void register_study_pareto(CLI::App& study, CommandStatus& status);

// `rwmi study stability` (study_stability_command.cpp), a subcommand of `rwmi study`.
void register_study_stability(CLI::App& study, CommandStatus& status);

// `rwmi study stress` (study_stress_command.cpp), added by register_study_command.
void register_study_stress(CLI::App& study, CommandStatus& status);

}  // namespace rwmi
