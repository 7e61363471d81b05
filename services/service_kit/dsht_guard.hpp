#pragma once
/// When a DSHT planner process may plan with its active set (docs/faults.md, "A restarted
/// planner").

#include "planning/dsht/hyperplane_trajectories.hpp"

#include <cstddef>

namespace mrnav::service_kit {

/// True when `active` is ready (Sec. 5.5.3) and `dsht` holds a hyperplane trajectory for each of
/// the `team_size - 1` teammates. HyperplaneTrajectories reports a set without teammates as
/// ready (no constraint to satisfy), which is right at the start of navigation, when every robot
/// is stationary, but not for a planner restarted mid-run before it has sensed its team: it would
/// plan with no teammate constraint at all. Such a planner holds (keeps executing the plan the
/// world already has) until every teammate is known and its window is complete.
[[nodiscard]] bool mayPlanWith(const planning::dsht::ActiveSet& active,
                               const planning::dsht::HyperplaneTrajectories& dsht, std::size_t team_size);

}  // namespace mrnav::service_kit
