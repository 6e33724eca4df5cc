// Minimal structured logging to stderr: "<time> <LEVEL> <component>: message".
#pragma once

#include <sstream>
#include <string>

namespace mapunc {

enum class LogLevel { kDebug, kInfo, kWarn, kError };

void SetLogLevel(LogLevel level);
LogLevel CurrentLogLevel();
/// "debug", "info", "warn" or "error"; throws std::invalid_argument naming the choices.
LogLevel ParseLogLevel(const std::string& name);
void LogLine(LogLevel level, const std::string& component, const std::string& message);

}  // namespace mapunc

#define MAPUNC_LOG(level, component, expr)                     \
  do {                                                         \
    std::ostringstream mapunc_log_os_;                         \
    mapunc_log_os_ << expr;                                    \
    ::mapunc::LogLine(level, component, mapunc_log_os_.str()); \
  } while (0)
#define LOG_INFO(component, expr) MAPUNC_LOG(::mapunc::LogLevel::kInfo, component, expr)
#define LOG_WARN(component, expr) MAPUNC_LOG(::mapunc::LogLevel::kWarn, component, expr)
#define LOG_ERROR(component, expr) MAPUNC_LOG(::mapunc::LogLevel::kError, component, expr)
#define LOG_DEBUG(component, expr) MAPUNC_LOG(::mapunc::LogLevel::kDebug, component, expr)
