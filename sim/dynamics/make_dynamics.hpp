#pragma once
/// Building the dynamics of one drawn run from its scenario: what the world process and the batch
/// lab both call (docs/physics.md "Using the dynamics").

#include <memory>
#include <string>

#include "core/config.hpp"
#include "dynamics/dynamic_obstacles.hpp"
#include "dynamics/dynamics.hpp"
#include "dynamics/rigid_body_dynamics.hpp"
#include "scenario/run_setup.hpp"
#include "scenario/scenario.hpp"

namespace mrnav::sim {

/// Which dynamics, with the parameters of each (the `stack.world` keys `dynamics`, `rigid_body`
/// and `dynamic_obstacles`).
struct DynamicsSetup {
  DynamicsKind kind{DynamicsKind::kKinematic};
  RigidBodyConfig rigid_body;
  DynamicObstaclesConfig dynamic_obstacles;
};

/// The dynamics of `run` (drawn from `scenario`): robots at their starts with their shapes;
/// for rigid_body the real map's obstacles merged into static boxes (mergedObstacles) and the
/// floor at workspace.min.z; dynamic obstacles drawn with run.seed. Throws core::ConfigError or
/// std::invalid_argument for an inconsistent setup (e.g. a vehicle list of the wrong size).
[[nodiscard]] std::unique_ptr<Dynamics> makeDynamics(const DynamicsSetup& setup, const scenario::Scenario& scenario,
                                                     const scenario::RunSetup& run);

}  // namespace mrnav::sim
