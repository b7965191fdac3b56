#pragma once
// Plain line-oriented logging to stderr, with a verbosity threshold.
#include <string>

namespace rwmi {

enum class LogLevel { kQuiet = 0, kWarning = 1, kInfo = 2, kDebug = 3 };

void set_log_level(LogLevel level);
LogLevel log_level();
void log_info(const std::string& message);
void log_warning(const std::string& message);
void log_debug(const std::string& message);

}  // namespace rwmi
