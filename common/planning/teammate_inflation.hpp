#pragma once
/// Teammate shapes grown for asynchronous planning. RLSS assumes that every robot plans at the
/// same instants from the same snapshot (Sec. 4.4); in the multi-process stack a teammate's
/// sensed state is older than the plan's start and the teammate may be mid-way through a
/// trajectory of its own. Growing its shape by how far it can move in that time keeps the
/// synchronous planner's assumptions approximately true (docs/design-decisions.md,
/// "Teammate inflation for asynchrony"). It is a heuristic, not a guarantee: DSHT (Ch. 5) is
/// the planners' way to be safe under asynchrony.

#include <vector>

#include "geometry/aligned_box.hpp"
#include "planning/planner.hpp"

namespace mrnav::planning {

/// A teammate's last sensed state.
struct TeammateState {
  RobotId id{};
  double stamp_s{0.0};                ///< time of the sensed state [s]
  geometry::AlignedBox shape;         ///< shape at the origin
  Vector3 position{Vector3::Zero()};  ///< [m], world
  Vector3 velocity{Vector3::Zero()};  ///< [m/s], world
};

/// Parameters of the inflation.
struct InflationConfig {
  double planning_lag_s{0.1};      ///< the shortest horizon a teammate is grown for [s], >= 0
  /// States older than this are silent [s], > 0: kept at their last position, grown by half the
  /// gap to the ego (the most the cap allows), never dropped.
  double teammate_timeout_s{2.0};
  double max_speed{3.67};          ///< team speed limit gamma_1 [m/s], > 0 (infinity = none)
  double max_acceleration{4.88};   ///< team acceleration limit gamma_2 [m/s^2], > 0
};

/// The teammates as the planner at time `at_s` with its shape `ego_shape` at `ego` senses them:
/// each shape translated to its position and grown by its reach over max(planning_lag_s, age) — min(gamma_1, |v| + gamma_2 h) h — but by at most
/// half the gap to the ego shape, so that both robots of a pair keep disjoint room (as buffered
/// Voronoi cells do) instead of failing to plan once they are close. A state older than
/// `teammate_timeout_s` (a silent teammate: crashed, frozen or cut off) gets the whole half gap.
[[nodiscard]] std::vector<SensedRobot> inflateTeammates(const std::vector<TeammateState>& teammates,
                                                        double at_s, const Vector3& ego,
                                                        const geometry::AlignedBox& ego_shape,
                                                        const InflationConfig& config);

}  // namespace mrnav::planning
