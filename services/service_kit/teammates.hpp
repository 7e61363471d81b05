#pragma once
/// Teammate bookkeeping shared by the per-robot services: the newest shape and state per robot.

#include "dds/samples.hpp"

#include <cstdint>
#include <map>
#include <vector>

namespace mrnav::service_kit {

/// Newest teammate sample per robot id.
using TeammateStates = std::map<std::uint32_t, dds::TeammateShapeStateSample>;

/// Merges `samples` into `latest`, keeping per robot the sample with the newest stamp and
/// skipping the robot `self`.
void keepNewest(TeammateStates& latest, std::vector<dds::TeammateShapeStateSample> samples, RobotId self);

}  // namespace mrnav::service_kit
