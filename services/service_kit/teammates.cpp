#include "service_kit/teammates.hpp"

#include <utility>

namespace mrnav::service_kit {

void keepNewest(TeammateStates& latest, std::vector<dds::TeammateShapeStateSample> samples, RobotId self) {
  for (dds::TeammateShapeStateSample& s : samples) {
    if (s.header.robot_id == self) {
      continue;
    }
    auto it = latest.find(s.header.robot_id.value);
    if (it == latest.end()) {
      latest.emplace(s.header.robot_id.value, std::move(s));
    } else if (s.header.stamp_s >= it->second.header.stamp_s) {
      it->second = std::move(s);
    }
  }
}

}  // namespace mrnav::service_kit
