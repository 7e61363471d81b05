#include "service_kit/logging.hpp"

#include "service_kit/options.hpp"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <map>

namespace mrnav::service_kit {

void setupLogging(const std::string& process, const std::optional<RobotId>& robot,
                  const std::string& level) {
  const std::map<std::string, spdlog::level::level_enum> levels{{"trace", spdlog::level::trace},
                                                                 {"debug", spdlog::level::debug},
                                                                 {"info", spdlog::level::info},
                                                                 {"warn", spdlog::level::warn},
                                                                 {"error", spdlog::level::err}};
  const auto found = levels.find(level);
  if (found == levels.end()) {
    throw UsageError("unknown log level '" + level + "'");
  }
  const spdlog::level::level_enum parsed = found->second;
  const std::string who = robot ? process + "/" + std::to_string(robot->value) : process;
  auto logger = spdlog::stderr_logger_mt(who);
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e [" + who + "] %l: %v");
  logger->set_level(parsed);
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
}

bool RateLimiter::allow() {
  const auto now = std::chrono::steady_clock::now();
  if (last_ && now - *last_ < interval_) {
    ++suppressed_;
    return false;
  }
  last_ = now;
  held_back_ = suppressed_;
  suppressed_ = 0;
  return true;
}

}  // namespace mrnav::service_kit
