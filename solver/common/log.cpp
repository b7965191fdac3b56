#include "solver/common/log.hpp"

#include <atomic>
#include <cstdio>

namespace rwmi {
namespace {
std::atomic<LogLevel> g_level{LogLevel::kInfo};

void emit(LogLevel level, const char* prefix, const std::string& message) {
  if (level > g_level.load()) return;
  std::fprintf(stderr, "%s%s\n", prefix, message.c_str());
}
}  // namespace

void set_log_level(LogLevel level) {
  g_level = level;
}
LogLevel log_level() {
  return g_level;
}
void log_info(const std::string& message) {
  emit(LogLevel::kInfo, "", message);
}
void log_warning(const std::string& message) {
  emit(LogLevel::kWarning, "warning: ", message);
}
void log_debug(const std::string& message) {
  emit(LogLevel::kDebug, "debug: ", message);
}

}  // namespace rwmi
