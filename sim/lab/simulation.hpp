#pragma once
/// The synchronized simulation of Sec. 4.6: every robot plans from the same snapshot, robots
/// follow their trajectories perfectly for one replanning period, failed plans keep the previous
/// trajectory, collisions are counted with the true shapes and colliding robots go on.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "geometry/aligned_box.hpp"
#include "metrics/metrics.hpp"
#include "scenario/planner_setup.hpp"
#include "scenario/scenario.hpp"
#include "scenario/run_setup.hpp"

namespace mrnav::lab {

/// One recorded position of one robot.
struct TrajectorySample {
  std::uint32_t robot{0};
  double t{0.0};  ///< simulated time [s]
  Vector3 position{Vector3::Zero()};
};

/// Wall-time statistics of one planner stage over a run's plan() calls.
struct StageStats {
  std::string stage;
  std::size_t calls{0};  ///< plan() calls that reported this stage
  double total_s{0.0};   ///< summed wall time [s]
  double max_s{0.0};     ///< largest single value [s]
};

/// Planning statistics of one run.
struct PlanningStats {
  /// Wall time of every plan() call (PlanResult::total_seconds) in call order [s].
  std::vector<double> call_seconds;
  /// Per-stage totals in the order stages first appeared.
  std::vector<StageStats> stages;
  /// Number of calls per PlanStatus name (toString(PlanStatus)), sorted by name.
  std::vector<std::pair<std::string, std::size_t>> status_counts;
};

/// One failed plan() call: the robot kept its previous trajectory, or executed the planner's
/// fallback plan (status "fallback").
struct PlanFailure {
  std::uint32_t robot{0};
  double t{0.0};        ///< simulated time of the call [s]
  std::string status;   ///< toString(PlanStatus), or "fallback"
  std::string message;  ///< PlanResult::message
};

/// Everything a run produced.
struct RunResult {
  std::size_t index{0};    ///< run number r
  std::uint64_t seed{0};   ///< seed the run was drawn with (S + r)
  double end_time_s{0.0};  ///< simulated time when the run ended [s]
  /// Why the run ended: "all_at_goal", "settled" (every robot at goal or stalled) or "duration".
  std::string end_reason;
  double wall_time_s{0.0};           ///< wall time of the run, world building included [s]
  std::size_t iterations{0};         ///< synchronized planning iterations
  std::vector<metrics::RobotOutcome> robots;  ///< outcomes with planning counters, by robot id
  PlanningStats planning;
  std::vector<PlanFailure> failures;       ///< every failed call, in call order
  std::vector<TrajectorySample> executed;  ///< executed positions every output period
  std::vector<TrajectorySample> desired;   ///< desired-trajectory waypoints with their times
  std::vector<geometry::AlignedBox> obstacle_boxes;  ///< real map (when recorded)
  std::vector<geometry::AlignedBox> prior_boxes;     ///< prior map unless it is the real one
  bool prior_is_obstacles{true};                     ///< the prior map is the real map
};

/// What a run records besides its metrics.
struct RunOptions {
  bool record_trajectories{true};  ///< fill RunResult::executed and ::desired
  bool record_maps{true};          ///< fill RunResult::obstacle_boxes and ::prior_boxes
  /// Called after every iteration with the simulated time reached [s] (from the run's thread).
  std::function<void(double)> progress;
};

/// Simulates one run of `scenario` on the drawn `world` with planners from `factory`.
/// Planner exceptions propagate. Collision sampling: every replanning period is cut into
/// n = ceil(v_max * period / collision_sample_distance) equal substeps (1 <= n <=
/// max_samples_per_period), v_max being the largest speed bound (control-point bound of the
/// first derivative) of the trajectories being executed, so no robot moves more than
/// collision_sample_distance between two collision samples.
[[nodiscard]] RunResult simulateRun(const scenario::Scenario& scenario,
                                    const scenario::RunSetup& world, const scenario::PlannerFactory& factory,
                                    const RunOptions& options = RunOptions());

/// Draws the world of seed `seed` (scenario::drawRun) and simulates it.
[[nodiscard]] RunResult simulateRun(const scenario::Scenario& scenario, std::uint64_t seed,
                                    const scenario::PlannerFactory& factory,
                                    const RunOptions& options = RunOptions());

}  // namespace mrnav::lab
