#pragma once
/// The planner interface every medium-horizon planner implements (RLSS, eBVC, and later DREAM,
/// BVC, AsyncBVC): environment (task inputs) / query (snapshot) / algorithm, after OMPL, with a
/// non-virtual plan() after Drake (conventions: "Shape of the code").

#include "core/stop_condition.hpp"
#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "geometry/convex_polytope.hpp"
#include "geometry/hyperplane.hpp"
#include "splines/piecewise_bezier.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace mrnav::map {
class ObstacleMap;
}

namespace mrnav::planning {

/// Task inputs (Sec. 4.5): fixed for a robot during navigation.
struct RobotTask {
  RobotId id{};
  /// Collision shape R0 at the origin: R(p) = R0 + p (axis-aligned box, Sec. 4.6).
  geometry::AlignedBox shape{geometry::AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2))};
  /// Convex workspace W the robot's shape must stay in.
  geometry::AlignedBox workspace{Vector3(-25, -25, 0), Vector3(25, 25, 5)};
  /// Desired trajectory d(t), t in [0, T] (T = duration()).
  splines::PiecewiseBezier desired;
  /// Continuity degree c: the plan is C^c and matches the current state up to derivative c.
  int continuity{2};
  /// Maximum derivative magnitudes gamma_k for k = 1..K (index 0 is gamma_1 = max speed) [m/s^k].
  std::vector<double> max_derivative{3.67, 4.88};
};

/// Another robot as sensed by the ego robot: its shape at its current position (Sec. 4.5, S).
struct SensedRobot {
  RobotId id{};
  geometry::AlignedBox shape;  ///< occupied region, world frame
  Vector3 position{Vector3::Zero()};
};

/// One constraining hyperplane of a teammate's separating-hyperplane trajectory (DSHT, Sec.
/// 5.5): the ego robot's shape must stay in `plane`'s half-space {x | n.x + a <= 0} for the
/// part of its plan the planner constrains (the whole plan for AsyncBVC and async RLSS, until
/// T_team for DREAM, Sec. 6.3.4).
struct TeammateConstraint {
  RobotId teammate{};
  geometry::Hyperplane plane;
};

/// Movement model M: R^3 -> R^3 of a dynamic obstacle (Sec. 6.2): its desired velocity at a
/// position. Implementations are immutable and thread-safe.
class MovementModel {
 public:
  virtual ~MovementModel() = default;
  /// Desired velocity [m/s] of an obstacle at `position` [m].
  [[nodiscard]] virtual Vector3 desiredVelocity(const Vector3& position) const = 0;
};

/// Interaction model I: R^12 -> R^3 of a dynamic obstacle (Sec. 6.2): the velocity it executes
/// given its position, its desired velocity and the ego robot's position and velocity.
class InteractionModel {
 public:
  virtual ~InteractionModel() = default;
  [[nodiscard]] virtual Vector3 velocity(const Vector3& obstacle_position,
                                         const Vector3& desired_velocity,
                                         const Vector3& robot_position,
                                         const Vector3& robot_velocity) const = 0;
};

/// One predicted behaviour model B = (M, I) of a dynamic obstacle with its probability
/// (Sec. 6.2; the probabilities of one obstacle sum to at most 1).
struct BehaviorHypothesis {
  std::shared_ptr<const MovementModel> movement;
  std::shared_ptr<const InteractionModel> interaction;
  double probability{1.0};
};

/// A dynamic obstacle as sensed by the ego robot (Sec. 6.2): shape R0 at the origin, current
/// (noisy) position and velocity, and its predicted behaviour models.
struct DynamicObstacle {
  std::uint32_t id{0};
  geometry::AlignedBox shape{geometry::AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2))};
  Vector3 position{Vector3::Zero()};  ///< [m, world frame]
  Vector3 velocity{Vector3::Zero()};  ///< [m/s, world frame]
  std::vector<BehaviorHypothesis> behaviors;
};

/// What the ego robot knows at a planning instant (the query). Every planner reads the fields
/// its algorithm senses and ignores the rest (RLSS and eBVC read state, robots, obstacles and
/// previous; docs/design-decisions.md "What a planner sees").
struct Snapshot {
  double time{0.0};                     ///< current timestamp T~ [s]
  /// Current state: state[k] is the k-th derivative of position, k = 0..continuity.
  std::vector<Vector3> state;
  std::vector<SensedRobot> robots;      ///< other robots (S)
  /// Static obstacles (O); null = none. Each box carries its existence probability
  /// (map::ObstacleBox, Sec. 6.2), which probabilistic planners (DREAM) read.
  const map::ObstacleMap* obstacles{nullptr};
  /// The robot's previous plan re-based to start at `time` (empty at the first iteration).
  splines::PiecewiseBezier previous;
  /// The active hyperplanes of every teammate's DSHT (Sec. 5.5); empty without DSHTs.
  std::vector<TeammateConstraint> teammate_constraints;
  /// Sensed dynamic obstacles with their behaviour predictions (Sec. 6.2); empty = none.
  std::vector<DynamicObstacle> dynamic_obstacles;
};

enum class PlanStatus {
  kSuccess,           ///< trajectory is valid and meets every constraint
  kSearchFailed,      ///< discrete planning found no usable path
  kOptimizationFailed,///< the QP was infeasible or the solver failed
  kDynamicsViolated,  ///< temporal rescaling budget spent without meeting the limits
  kTimeLimit,         ///< the stop condition fired
  kInvalidInput,      ///< the snapshot failed validation (see message)
};
[[nodiscard]] const char* toString(PlanStatus s);

/// Wall time of one stage of a plan() call.
struct StageTiming {
  std::string stage;
  double seconds{0.0};
};

struct PlanResult {
  PlanStatus status{PlanStatus::kInvalidInput};
  splines::PiecewiseBezier trajectory;  ///< starts at the snapshot's time (local t = 0)
  std::vector<StageTiming> stages;      ///< per-stage wall time, in pipeline order
  double total_seconds{0.0};            ///< wall time of the whole plan() call
  std::string message;                  ///< human-readable detail on failure
  /// The trajectory is the planner's safe fallback (e.g. RLSS's stop-in-cell plan), not its
  /// nominal plan; status is kSuccess and `message` says why the nominal plan failed.
  bool fallback{false};
  /// With a failure status: the current state already violates the planner's robot-robot
  /// constraints (the robot's collision shape is on a teammate's side of a separating plane),
  /// so no plan exists until the constraints change; when it lasts this is the
  /// synchronization-induced deadlock of Sec. 5.6.4 (Fig. 5.5).
  bool start_infeasible{false};
  [[nodiscard]] bool ok() const { return status == PlanStatus::kSuccess; }
};

/// A receding-horizon planner for one robot. Identity type: not copyable.
class Planner {
 public:
  explicit Planner(RobotTask task);
  virtual ~Planner() = default;
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Validates the snapshot (state size, finite values everywhere, behaviour probabilities in
  /// [0, 1] summing to at most 1), times the call, runs doPlan(), checks
  /// that a successful trajectory starts at the current state; never throws for planning failures.
  [[nodiscard]] PlanResult plan(const Snapshot& snapshot,
                                const core::StopCondition& stop = core::StopCondition());
  [[nodiscard]] const RobotTask& task() const { return task_; }
  [[nodiscard]] virtual const char* name() const = 0;

 private:
  virtual PlanResult doPlan(const Snapshot& snapshot, const core::StopCondition& stop) = 0;
  RobotTask task_;
};

}  // namespace mrnav::planning
