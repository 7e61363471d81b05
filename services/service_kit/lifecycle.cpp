#include "service_kit/lifecycle.hpp"

#include "dds/clock.hpp"
#include "dds/topics.hpp"

#include <spdlog/spdlog.h>

#include <utility>

namespace mrnav::service_kit {

Lifecycle::Lifecycle(const dds::Participant& participant, std::string process, std::optional<RobotId> robot)
    : process_(std::move(process)),
      robot_(robot),
      writer_(participant, dds::topics::kLifecycle, dds::qos::kEventWriter) {}

void Lifecycle::report(dds::LifecycleState state, const std::string& detail) {
  spdlog::info("lifecycle {}: {}", dds::toString(state), detail);
  dds::LifecycleEventSample sample;
  dds::WallClock wall;
  sample.header.stamp_s = wall.now();
  sample.header.time_source = dds::TimeSource::kWall;
  sample.header.robot_id = robot_.value_or(dds::kNoRobot);
  sample.process_name = process_;
  sample.state = state;
  sample.detail = detail;
  if (!writer_.write(std::move(sample))) {
    spdlog::warn("lifecycle {}: publication refused by Fast DDS", dds::toString(state));
  }
}

bool Lifecycle::waitForReaders(std::int32_t count, std::chrono::nanoseconds timeout) {
  return writer_.waitForMatched(count, timeout);
}

}  // namespace mrnav::service_kit
