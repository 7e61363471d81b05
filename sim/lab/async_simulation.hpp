#pragma once
/// The asynchronous simulation of Sec. 5.6 (internal to the lab; simulation.hpp is the API).

#include <optional>

#include "lab/simulation.hpp"
#include "planning/dsht/mutual_separation.hpp"
#include "planning/registry.hpp"

namespace mrnav::lab::detail {

/// Simulates one run with per-robot planning periods, phases and durations
/// (scenario.simulation.asynchrony; when it is off, every robot plans at k * replanning_period
/// and plans take effect at once). With `separator`, every robot keeps a
/// dsht::HyperplaneTrajectories with that Omega fed with the true shapes at the detection rate,
/// plans with its active set (holding when it says so) and broadcasts its success signals over
/// a comm::SimulatedBroadcast with the scenario's delay and loss. docs/lab.md "Asynchronous runs".
/// Dynamic obstacles reach the planners as `obstacle_input` says (detail::ObstacleWorld).
[[nodiscard]] RunResult simulateAsynchronousRun(
    const scenario::Scenario& scenario, const scenario::RunSetup& world,
    const scenario::PlannerFactory& factory, const RunOptions& options,
    const std::optional<planning::dsht::SeparatorKind>& separator,
    planning::DynamicObstacleInput obstacle_input = planning::DynamicObstacleInput::kAsRobots);

}  // namespace mrnav::lab::detail
