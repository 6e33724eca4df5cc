#include "dds/fastdds_log.hpp"

#include <fastdds/dds/log/Log.hpp>
#include <memory>
#include <mutex>
#include <string>

#include "common/log.hpp"

namespace mapunc::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;

class ProjectLogConsumer : public fdds::LogConsumer {
 public:
  void Consume(const fdds::Log::Entry& entry) override {
    const LogLevel level = entry.kind == fdds::Log::Kind::Error     ? LogLevel::kError
                           : entry.kind == fdds::Log::Kind::Warning ? LogLevel::kWarn
                                                                    : LogLevel::kDebug;
    const char* category = entry.context.category ? entry.context.category : "";
    LogLine(level, "fastdds", std::string("[") + category + "] " + entry.message);
  }
};

}  // namespace

void RouteFastDdsLog() {
  static std::once_flag once;
  std::call_once(once, [] {
    fdds::Log::ClearConsumers();
    fdds::Log::RegisterConsumer(std::make_unique<ProjectLogConsumer>());
    // Fast DDS's own default, errors only, unless debugging: its warnings are mostly about
    // resource sizing the profiles chose on purpose (a reader's history capped by the writer's).
    fdds::Log::SetVerbosity(CurrentLogLevel() == LogLevel::kDebug ? fdds::Log::Kind::Info
                                                                  : fdds::Log::Kind::Error);
  });
}

}  // namespace mapunc::dds
