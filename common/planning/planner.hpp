#pragma once
/// The planner interface every medium-horizon planner implements (RLSS, eBVC, and later DREAM,
/// BVC, AsyncBVC): environment (task inputs) / query (snapshot) / algorithm, after OMPL, with a
/// non-virtual plan() after Drake (conventions: "Shape of the code").

#include "core/stop_condition.hpp"
#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "geometry/convex_polytope.hpp"
#include "splines/piecewise_bezier.hpp"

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

/// What the ego robot knows at a planning instant (the query).
struct Snapshot {
  double time{0.0};                     ///< current timestamp T~ [s]
  /// Current state: state[k] is the k-th derivative of position, k = 0..continuity.
  std::vector<Vector3> state;
  std::vector<SensedRobot> robots;      ///< other robots (S)
  const map::ObstacleMap* obstacles{nullptr};  ///< static obstacles (O); null = none
  /// The robot's previous plan re-based to start at `time` (empty at the first iteration).
  splines::PiecewiseBezier previous;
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
  [[nodiscard]] bool ok() const { return status == PlanStatus::kSuccess; }
};

/// A receding-horizon planner for one robot. Identity type: not copyable.
class Planner {
 public:
  explicit Planner(RobotTask task);
  virtual ~Planner() = default;
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Validates the snapshot (state size and finiteness), times the call, runs doPlan(), checks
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
