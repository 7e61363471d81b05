#pragma once
/// The batch lab's simulation. Synchronized (Sec. 4.6): every robot plans from the same snapshot,
/// robots follow their trajectories perfectly for one replanning period, failed plans keep the
/// previous trajectory, collisions are counted with the true shapes and colliding robots go on.
/// Asynchronous (Sec. 5.6, `simulation.asynchrony`, and every planner with DSHT constraints):
/// each robot plans with its own period and phase, plans take effect a planning duration later,
/// and DSHT planners get their teammate constraints from per-robot hyperplane trajectories fed
/// at the detection rate, with success signals over a simulated lossy medium (docs/lab.md
/// "Asynchronous runs"). With `simulation.dynamics: rigid_body` the robots are Bullet quadrotors
/// that track those trajectories with Lee + SBC, planners start from their projected odometry
/// and collisions are counted on the bodies (lab/rigid_body_motion.hpp, docs/lab.md).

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

/// DSHT bookkeeping and signal traffic of one run (asynchronous runs of DSHT planners).
struct DshtRunStats {
  bool used{false};                     ///< the planner avoided teammates through DSHTs
  std::uint64_t signals_broadcast{0};   ///< success signals sent (accepted own successes)
  std::uint64_t signals_repeated{0};    ///< newest own signals sent again (repeat_signals)
  std::uint64_t signals_dropped{0};     ///< lost in the medium
  std::uint64_t signal_deliveries{0};   ///< (signal, receiver) pairs delivered
  std::uint64_t signals_stale{0};       ///< delivered but not newer than T_ij (re-ordered)
  std::uint64_t holds{0};               ///< planning instants skipped (active set on hold)
  std::uint64_t gaps{0};                ///< trajectory resets after missing frames
  std::uint64_t capacity_resets{0};     ///< trajectory resets at capacity_per_teammate
  std::uint64_t bound_violations{0};    ///< own plans later than U after the previous stamp
  std::size_t active_sets{0};           ///< ready active sets handed to the planner
  std::size_t max_constraints{0};       ///< largest active set (hyperplanes)
  double constraints_sum{0.0};          ///< summed active-set sizes (mean = sum / active_sets)
};

/// The quadrotors of a rigid-body run (`simulation.dynamics: rigid_body`, docs/lab.md).
struct RigidBodyRunStats {
  bool used{false};                  ///< the run flew rigid bodies
  std::uint64_t physics_steps{0};    ///< fixed world steps taken
  std::uint64_t control_steps{0};    ///< controller steps, summed over robots
  /// Tracking error |p - p_ref| of the centre of mass at the control instants [m]: largest and
  /// RMS over every robot's steps.
  double max_tracking_error_m{0.0};
  double rms_tracking_error_m{0.0};
  std::uint64_t sbc_modified{0};     ///< SBC steps that changed the desired acceleration
  std::uint64_t sbc_braking{0};      ///< SBC steps that braked (QP infeasible or solver failure)
  std::uint64_t sbc_inside{0};       ///< SBC steps with a neighbour inside its safety distance
  std::uint64_t open_loop_projections{0};    ///< plans started along the executed plan
  std::uint64_t closed_loop_projections{0};  ///< plans started from the odometry
};

/// Everything a run produced.
struct RunResult {
  std::size_t index{0};    ///< run number r
  std::uint64_t seed{0};   ///< seed the run was drawn with (S + r)
  double end_time_s{0.0};  ///< simulated time when the run ended [s]
  /// Why the run ended: "all_at_goal", "settled" (every robot at goal or stalled) or "duration".
  std::string end_reason;
  double wall_time_s{0.0};           ///< wall time of the run, world building included [s]
  /// Synchronized planning iterations; asynchronous runs: planning instants of all robots.
  std::size_t iterations{0};
  DshtRunStats dsht;                 ///< DSHT bookkeeping (asynchronous DSHT runs)
  std::size_t dynamic_obstacles{0};  ///< dynamic obstacles simulated (scenario dynamic_obstacles.count)
  /// Observations the robots fed their behaviour predictors (planners that read predictions).
  std::uint64_t predictor_observations{0};
  RigidBodyRunStats rigid_body;      ///< controller and projection counters (rigid-body runs)
  std::vector<metrics::RobotOutcome> robots;  ///< outcomes with planning counters, by robot id
  PlanningStats planning;
  std::vector<PlanFailure> failures;       ///< every failed call, in call order
  std::vector<metrics::CollisionEvent> collision_events;  ///< every contact (metrics::MetricsRecorder), by start
  std::vector<TrajectorySample> executed;  ///< executed positions every output period
  std::vector<TrajectorySample> desired;   ///< desired-trajectory waypoints with their times
  std::vector<geometry::AlignedBox> obstacle_boxes;  ///< real map (when recorded)
  std::vector<geometry::AlignedBox> prior_boxes;     ///< prior map unless it is the real one
  bool prior_is_obstacles{true};                     ///< the prior map is the real map
};

/// Watches a run as it is simulated (scene recordings, sim/lab/scene_recording.hpp). Called from
/// the run's thread, in this order: started, then per iteration planned() for every robot and
/// sampled() for every collision sample, then finished().
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// The drawn world, before the first iteration.
  virtual void started(const scenario::RunSetup& world) = 0;
  /// Robot `robot` planned at time t; a successful `plan` (fallbacks included) is executed from
  /// t, a failed one leaves the previous trajectory.
  virtual void planned(std::uint32_t robot, double t, const planning::PlanResult& plan) = 0;
  /// A collision sample at time t (t = 0 first, every period's end included): every robot's
  /// position and the metrics after the sample.
  virtual void sampled(double t, const Points& positions, const metrics::MetricsRecorder& metrics) = 0;
  /// The run ended with `result`.
  virtual void finished(const RunResult& result) = 0;
};

/// What a run records besides its metrics.
struct RunOptions {
  bool record_trajectories{true};  ///< fill RunResult::executed and ::desired
  bool record_maps{true};          ///< fill RunResult::obstacle_boxes and ::prior_boxes
  /// Called after every iteration with the simulated time reached [s] (from the run's thread).
  std::function<void(double)> progress;
  /// Watches the run when set (not owned; must outlive the run).
  RunObserver* observer{nullptr};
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
