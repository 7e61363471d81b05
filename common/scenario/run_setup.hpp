#pragma once
/// One drawn run of a scenario (RunSetup): the maps, robots and desired trajectories drawn with
/// the run's seed. Not to be confused with the world process (services/world) or the world
/// dynamics (sim/dynamics).

#include <cstdint>
#include <memory>
#include <vector>

#include "map/obstacle_map.hpp"
#include "planning/planner.hpp"
#include "scenario/scenario.hpp"

namespace mrnav::scenario {

/// One robot of a run: its planner task (shape, workspace, desired trajectory, continuity,
/// limits) and its start and goal.
struct RobotSetup {
  planning::RobotTask task;        ///< what the robot's planner is built with
  Vector3 start{Vector3::Zero()};  ///< start position [m]
  Vector3 goal{Vector3::Zero()};   ///< goal position [m]
  Points desired_waypoints;        ///< the path the desired trajectory was timed from
  bool desired_fallback{false};    ///< see DesiredPath::fallback
};

/// Everything a run needs; maps are shared and immutable.
struct RunSetup {
  std::uint64_t seed{0};
  std::shared_ptr<const map::ObstacleMap> obstacles;  ///< real static obstacles
  std::shared_ptr<const map::ObstacleMap> prior;      ///< map the desired trajectories used
  bool prior_is_obstacles{true};                      ///< prior_map.kind was `same`
  std::vector<RobotSetup> robots;                     ///< in robot id order
};

/// Builds one map from its source: generated maps use `seed + source.seed_offset` and keep
/// balls of `source.robot_clearance` around every point of `keep_free` clear; files resolve
/// against `base_dir`. Throws std::invalid_argument for kind `same`, std::runtime_error when a
/// file cannot be read, and what the generators throw.
[[nodiscard]] map::ObstacleMap buildMap(const MapSource& source, std::uint64_t seed,
                                        const std::string& base_dir, const Points& keep_free = {});

/// Draws the run with seed `seed`: real map, prior map, robots and desired trajectories.
[[nodiscard]] RunSetup drawRun(const Scenario& scenario, std::uint64_t seed);

/// When each robot plans (Sec. 5.6.5 "planning start/end time mismatch"): robot i starts its
/// iterations at phase[i] + k * period[i], k = 0, 1, ...
struct PlanningSchedule {
  std::vector<double> period;  ///< robot i's planning period [s], > 0
  std::vector<double> phase;   ///< robot i's first planning start [s], in [0, period[i])
};

/// The planning schedule of the run with seed `seed` (simulation.asynchrony): asynchrony off
/// gives every robot replanning_period and phase 0; on, robot i's period is drawn uniformly from
/// [period_min, period_max] (0 = replanning_period) and, with phase `random`, its phase uniformly
/// from [0, period_i), from a stream of the run seed independent of drawRun's. The lab's
/// asynchronous simulation and the stack's planner service use it, so a seed gives both the
/// same schedule.
[[nodiscard]] PlanningSchedule drawPlanningSchedule(const Scenario& scenario, std::uint64_t seed);

}  // namespace mrnav::scenario
