#pragma once
/// The lab's rigid-body robots (`simulation.dynamics: rigid_body`, docs/lab.md "Rigid-body
/// dynamics", internal to the lab): every robot is a Bullet quadrotor of sim::RigidBodyDynamics
/// that tracks the trajectory the lab has it execute (detail::Motion) with the Lee controller at
/// the controller's rate, optionally through the safety barrier filter against its teammates and
/// the static obstacles (Ch. 7.2.3, Fig. 7.3, App. C.6); the planners start from the body's
/// odometry through the state projection of App. C.5.1 (planning::PlanHistory, as the planner
/// service does), and collisions are counted on the bodies' true positions.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "control/lee_controller.hpp"
#include "control/sbc.hpp"
#include "dynamics/dynamics.hpp"
#include "dynamics/rigid_body_dynamics.hpp"
#include "lab/simulation.hpp"
#include "planning/plan_history.hpp"
#include "scenario/run_setup.hpp"
#include "scenario/scenario.hpp"
#include "splines/piecewise_bezier.hpp"

namespace mrnav::lab::detail {

class Motion;

/// The vehicles and controllers of a rigid-body lab run, in the stack's vocabulary so that one
/// scenario file flies the same quadrotors in the lab and in the stack: read from the file's
/// `stack:` section (kept verbatim in Scenario::extensions), every key optional.
struct RigidBodyLabConfig {
  sim::RigidBodyConfig rigid_body;  ///< `stack.world.rigid_body`: physics step, vehicles, contacts
  bool sbc{true};                   ///< `stack.controller.sbc`: safety barrier filter on
  control::ControllerConfig lee;    ///< `stack.controller.lee`: gains and control rate
  control::SbcConfig safety;        ///< `stack.controller.safety`: barrier parameters
  /// `stack.planner.projection_tolerance_m`: odometry within this distance of the executed plan
  /// counts as following it (open-loop projection, App. C.5.1) [m], > 0.
  double projection_tolerance_m{0.05};
};

/// The RigidBodyLabConfig of `scenario`. Throws core::ConfigError naming the dotted `stack.*`
/// key of every violation (unknown keys inside the sections read, wrong types, invalid values).
[[nodiscard]] RigidBodyLabConfig rigidBodyLabConfig(const scenario::Scenario& scenario);

/// The quadrotors of one run. Identity type. The world is stepped lazily and only forwards: a
/// query at time t first advances it to the first physics step at or after t; control instants
/// are the physics steps every round(1 / (rate_hz * step_s)) steps, and the command of an
/// instant is computed when the world steps on from it, so a trajectory the lab switches to at
/// t is tracked from the first control instant >= t. Queries may look back by the longest
/// planning period (replanning_period, asynchrony.period_max) plus 1 s, more than the lab's
/// longest interval between two events; older ones throw std::logic_error.
class RigidBodyMotion {
 public:
  /// `references[i]` is what robot i is to execute (the lab's Team::motions; read at every
  /// control instant, must outlive this). Throws core::ConfigError or std::invalid_argument for
  /// an inconsistent setup (e.g. a vehicle list of the wrong size).
  RigidBodyMotion(const scenario::Scenario& scenario, const scenario::RunSetup& world,
                  const std::vector<Motion>& references);
  ~RigidBodyMotion();
  RigidBodyMotion(const RigidBodyMotion&) = delete;
  RigidBodyMotion& operator=(const RigidBodyMotion&) = delete;

  /// Every body's centre of mass at time t, linear between physics steps (one buffer,
  /// overwritten by the next call).
  [[nodiscard]] const Points& positionsAt(double t);
  /// Every body's velocity at time t, linear between physics steps (one buffer of its own,
  /// overwritten by the next call).
  [[nodiscard]] const Points& velocitiesAt(double t);
  /// Body i's centre of mass at time t.
  [[nodiscard]] Vector3 position(std::size_t i, double t);
  /// The initial state of a plan of robot i sensed at `sensed` and starting at `start` >=
  /// sensed: PlanHistory::project of the body's odometry at `sensed` with the configured
  /// tolerance (the executed plan at `start` when the body follows it, the odometry at constant
  /// velocity otherwise).
  [[nodiscard]] planning::ProjectedState plannerState(std::size_t i, double sensed, double start,
                                                      int continuity);
  /// Robot i will execute `trajectory` from `start` (recorded for the projection).
  void planned(std::size_t i, const splines::PiecewiseBezier& trajectory, double start);
  /// The counters of the run so far.
  [[nodiscard]] RigidBodyRunStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mrnav::lab::detail
