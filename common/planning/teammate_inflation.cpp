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
    const double horizon = std::max(age, config.planning_lag_s);
    const double reach =
        std::min(config.max_speed, s.velocity.norm() + config.max_acceleration * horizon) * horizon;
    const geometry::AlignedBox occupied = s.shape.translated(s.position);
    const double gap = occupied.distance(ego_box);
    // A silent teammate (state older than the timeout) may be anywhere: it keeps its last
    // position and gets all the room the cap allows, never dropped (docs/faults.md, "Silent
    // teammates").
    const double grow = age > config.teammate_timeout_s ? 0.5 * gap
                                                         : std::min(std::isfinite(reach) ? reach : 0.0, 0.5 * gap);
    SensedRobot r;
    r.id = s.id;
    r.position = s.position;
    r.shape = occupied.inflated(grow);
    out.push_back(r);
  }
  return out;
}

}  // namespace mrnav::planning
