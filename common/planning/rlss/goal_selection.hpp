#pragma once
/// Goal selection of RLSS (Sec. 4.5.1, Alg. 1, eq. 4.9).

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "map/obstacle_map.hpp"
#include "planning/rlss/rlss_config.hpp"
#include "splines/piecewise_bezier.hpp"

#include <vector>

namespace mrnav::planning::rlss {

/// Inputs of Alg. 1 (sensed robots S, obstacles O, position p, timestamp T~) and the task inputs
/// it uses (R, d(t), W). The references must outlive the call.
struct GoalSelectionInput {
  const splines::PiecewiseBezier* desired{nullptr};          ///< d(t) on [0, T], absolute time
  geometry::AlignedBox shape;                                ///< R0
  geometry::AlignedBox workspace;                            ///< W
  const std::vector<geometry::AlignedBox>* robots{nullptr};  ///< S (may be null)
  const map::ObstacleMap* obstacles{nullptr};                ///< O (may be null)
  Vector3 position{Vector3::Zero()};                         ///< p
  double time{0.0};                                          ///< T~ [s]
};

struct GoalSelectionResult {
  Vector3 goal{Vector3::Zero()};  ///< g
  double goal_time{0.0};          ///< T' [s]
  bool on_desired{false};         ///< false when (4.9) is infeasible and (p, T~) is returned
  int evaluations{0};             ///< candidate timestamps tested
};

/// Workspace axes with at most this much room for the robot [m] are planar axes (see
/// clearOfObjects()).
inline constexpr double kThinAxis = 1e-6;

/// True when R(x) = R0 + x is at least `distance` away from every robot and obstacle box and from
/// the boundary of W while inside W (the constraint of eq. 4.9), with exact Euclidean box
/// distances; workspace faces along thin axes (room <= kThinAxis) only require containment.
/// `scratch` holds map query results.
[[nodiscard]] bool clearOfObjects(const GoalSelectionInput& input, const Vector3& x,
                                  double distance, std::vector<map::ObstacleBox>& scratch);

/// Alg. 1: solves eq. 4.9 by linear search over t in [0, T] outward from clamp(T~ + tau, 0, T)
/// with steps of goal_search_time_step (later times first on ties), and returns (d(T'), T'), or
/// (p, T~) when no timestamp is safe. Throws std::invalid_argument when `desired` is null/empty.
[[nodiscard]] GoalSelectionResult selectGoal(const GoalSelectionInput& input,
                                             const RlssConfig& config,
                                             std::vector<map::ObstacleBox>& scratch);

}  // namespace mrnav::planning::rlss
