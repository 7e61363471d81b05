#include "service_kit/start_check.hpp"

#include "dds/topics.hpp"

#include <algorithm>

namespace mrnav::service_kit {

StartCheck teammateReaders(const StackScenario& config, std::size_t robots, int recorders, std::int32_t matched) {
  const auto team = static_cast<std::int32_t>(robots);
  StartCheck check{dds::topics::kTeammateShapesStates, "readers (", 0, matched};
  std::string sep;
  for (const std::string& module : robotModules(config)) {
    if (module == "medium_horizon_planner" || module == "safe_controller") {
      check.expected += team;
      check.remote += sep + std::to_string(team) + " " + module;
      sep = ", ";
    }
  }
  const std::int32_t recording = std::max(0, recorders);
  check.expected += recording;
  check.remote += sep + std::to_string(recording) + " recorder)";
  return check;
}

std::string missingEndpoints(const std::vector<StartCheck>& checks) {
  std::string out;
  for (const StartCheck& c : checks) {
    if (!c.ready()) {
      out += (out.empty() ? "" : "; ") + c.topic + ": " + std::to_string(c.matched) + " of " +
             std::to_string(c.expected) + " " + c.remote;
    }
  }
  return out;
}

}  // namespace mrnav::service_kit
