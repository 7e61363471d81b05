#include "planning/teammate_inflation.hpp"

#include <algorithm>
#include <cmath>

namespace mrnav::planning {

std::vector<SensedRobot> inflateTeammates(const std::vector<TeammateState>& teammates, double at_s,
                                          const Vector3& ego, const geometry::AlignedBox& ego_shape,
                                          const InflationConfig& config) {
  std::vector<SensedRobot> out;
  const geometry::AlignedBox ego_box = ego_shape.translated(ego);
  for (const TeammateState& s : teammates) {
    const double age = at_s - s.stamp_s;
    if (age > config.teammate_timeout_s) {
      continue;
    }
    const double horizon = std::max(age, config.planning_lag_s);
    const double reach =
        std::min(config.max_speed, s.velocity.norm() + config.max_acceleration * horizon) * horizon;
    const geometry::AlignedBox occupied = s.shape.translated(s.position);
    const double gap = occupied.distance(ego_box);
    SensedRobot r;
    r.id = s.id;
    r.position = s.position;
    r.shape = occupied.inflated(std::min(std::isfinite(reach) ? reach : 0.0, 0.5 * gap));
    out.push_back(r);
  }
  return out;
}

}  // namespace mrnav::planning
