// The lab with rigid-body quadrotors (simulation.dynamics: rigid_body, docs/lab.md "Rigid-body
// dynamics"): RLSS plans from the bodies' projected odometry, Lee + SBC fly them on Bullet.
#include <gtest/gtest.h>

#include <string>

#include "core/config.hpp"
#include "lab/rigid_body_motion.hpp"
#include "lab/run_support.hpp"
#include "lab/simulation.hpp"
#include "scenario/planner_setup.hpp"
#include "scenario/run_setup.hpp"

namespace mrnav::lab {
namespace {

/// Two quadrotors swapping almost head-on (0.4 m lateral offset) at 2.5 m height, RLSS with
/// velocity continuity; `extra` is appended to the YAML (top-level keys).
scenario::Scenario swap(const std::string& extra = "") {
  const std::string text =
      "name: rigid_swap\nduration: 25\nreplanning_period: 0.1\n"
      "workspace: {min: [-5, -3, 0], max: [5, 3, 4]}\n"
      "robots: {formation: list, list: [{start: [-3, -0.2, 2.5], goal: [3, -0.2, 2.5]},"
      " {start: [3, 0.2, 2.5], goal: [-3, 0.2, 2.5]}],"
      " shape: {size: [0.2, 0.2, 0.2]}, max_derivative: [2.0, 4.0], continuity: 1}\n"
      "desired: {kind: straight, speed: 1.0}\n"
      "planner: {name: rlss, rlss: {planning_horizon: 3.0, search_step: 0.5, safety_duration: 0.11,"
      " obstacle_check_distance: 1.0, robot_check_distance: 2.0, bezier_degree: 8}}\n"
      "metrics: {stop_when_settled: false}\n"
      "simulation: {dynamics: rigid_body, output_period: 0.05}\n" +
      extra;
  return scenario::loadScenario(YAML::Load(text), ".", {"stack"});
}

RunResult runOnce(const scenario::Scenario& s) { return simulateRun(s, s.seed, scenario::plannerFactory(s)); }

TEST(RigidBodyLab, TwoQuadrotorsReachTheirGoalsWithoutCollisionAndTrackTheirPlans) {
  const scenario::Scenario s = swap();
  const RunResult run = runOnce(s);
  EXPECT_EQ(run.end_reason, "all_at_goal");
  ASSERT_EQ(run.robots.size(), 2U);
  for (const metrics::RobotOutcome& o : run.robots) {
    EXPECT_TRUE(o.reached_goal) << "robot " << o.id.value;
    EXPECT_FALSE(o.collided) << "robot " << o.id.value;
  }
  EXPECT_TRUE(run.collision_events.empty());
  const RigidBodyRunStats& rb = run.rigid_body;
  ASSERT_TRUE(rb.used);
  EXPECT_GT(rb.physics_steps, 1000U);
  // 100 Hz control for each of the two robots on a 1 kHz world.
  EXPECT_NEAR(static_cast<double>(rb.control_steps), 2.0 * static_cast<double>(rb.physics_steps) / 10.0, 2.0);
  // The plans are flown within the planner's projection tolerance (5 cm) on average, and the
  // bodies do not leave them by more than 15 cm.
  EXPECT_LT(rb.rms_tracking_error_m, 0.05);
  EXPECT_LT(rb.max_tracking_error_m, 0.15);
  EXPECT_GT(rb.max_tracking_error_m, 0.0);  // real bodies do not track exactly
  EXPECT_GT(rb.open_loop_projections, 10 * rb.closed_loop_projections);
  // The executed positions are the bodies': they end at rest within the goal distance.
  for (const metrics::RobotOutcome& o : run.robots) {
    EXPECT_LT((o.final_position - s.endpoints()[o.id.value].goal).norm(), s.metrics.goal_reach_distance);
  }
}

TEST(RigidBodyLab, SameSeedGivesIdenticalRuns) {
  const scenario::Scenario s = swap();
  const RunResult a = runOnce(s);
  const RunResult b = runOnce(s);
  ASSERT_EQ(a.executed.size(), b.executed.size());
  ASSERT_FALSE(a.executed.empty());
  for (std::size_t k = 0; k < a.executed.size(); ++k) {
    EXPECT_EQ(a.executed[k].robot, b.executed[k].robot);
    EXPECT_EQ(a.executed[k].t, b.executed[k].t);
    EXPECT_EQ(a.executed[k].position, b.executed[k].position) << "sample " << k;
  }
  EXPECT_EQ(a.end_time_s, b.end_time_s);
  EXPECT_EQ(a.rigid_body.physics_steps, b.rigid_body.physics_steps);
  EXPECT_EQ(a.rigid_body.max_tracking_error_m, b.rigid_body.max_tracking_error_m);
  EXPECT_EQ(a.rigid_body.rms_tracking_error_m, b.rigid_body.rms_tracking_error_m);
  EXPECT_EQ(a.rigid_body.sbc_modified, b.rigid_body.sbc_modified);
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    EXPECT_EQ(a.robots[i].final_position, b.robots[i].final_position);
    EXPECT_EQ(a.robots[i].path_length_m, b.robots[i].path_length_m);
  }
}

TEST(RigidBodyLab, KinematicRunsHaveNoRigidBodyCounters) {
  scenario::Scenario s = swap();
  s.simulation.dynamics = scenario::DynamicsKind::kKinematic;
  const RunResult run = runOnce(s);
  EXPECT_FALSE(run.rigid_body.used);
  EXPECT_EQ(run.end_reason, "all_at_goal");
}

TEST(RigidBodyLab, ReadsTheVehiclesAndControllerOfTheStackSection) {
  const scenario::Scenario s = swap(
      "stack:\n"
      "  world: {dynamics: rigid_body, rigid_body: {step_s: 0.002, vehicle: {mass: 1.0}}}\n"
      "  controller: {sbc: false, reference: reference, lee: {rate_hz: 50}, safety: {gamma: 0.5}}\n"
      "  planner: {projection_tolerance_m: 0.2}\n");
  const detail::RigidBodyLabConfig c = detail::rigidBodyLabConfig(s);
  EXPECT_EQ(c.rigid_body.step_s, 0.002);
  EXPECT_EQ(c.rigid_body.vehicle.mass, 1.0);
  EXPECT_FALSE(c.sbc);
  EXPECT_EQ(c.lee.rate_hz, 50.0);
  EXPECT_EQ(c.safety.gamma, 0.5);
  EXPECT_EQ(c.projection_tolerance_m, 0.2);
  // Without a stack section: the stack's defaults.
  const detail::RigidBodyLabConfig d = detail::rigidBodyLabConfig(swap());
  EXPECT_TRUE(d.sbc);
  EXPECT_EQ(d.rigid_body.step_s, 0.001);
  EXPECT_EQ(d.lee.rate_hz, 100.0);
  EXPECT_EQ(d.projection_tolerance_m, 0.05);
}

TEST(RigidBodyLab, InvalidStackParametersAreConfigErrorsNamingTheKey) {
  const scenario::Scenario s = swap(
      "stack:\n"
      "  world: {rigid_body: {step_s: -1}}\n"
      "  controller: {sbc: maybe, lee: {rate_hz: 100, typo: 1}}\n"
      "  planner: {projection_tolerance_m: 0}\n");
  try {
    (void)detail::rigidBodyLabConfig(s);
    FAIL() << "expected a ConfigError";
  } catch (const core::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("stack.world.rigid_body.step_s"), std::string::npos) << what;
    EXPECT_NE(what.find("stack.controller.lee.typo"), std::string::npos) << what;
    EXPECT_NE(what.find("stack.controller.sbc"), std::string::npos) << what;
    EXPECT_NE(what.find("stack.planner.projection_tolerance_m"), std::string::npos) << what;
  }
  // The run refuses to start with them.
  EXPECT_THROW((void)runOnce(s), core::ConfigError);
}

TEST(RigidBodyLab, BodiesHoldTheirStartsAndOldQueriesAreRefused) {
  const scenario::Scenario s = swap();
  const scenario::RunSetup world = scenario::drawRun(s, s.seed);
  const std::vector<detail::Motion> holds{detail::Motion(world.robots[0].start),
                                          detail::Motion(world.robots[1].start)};
  detail::RigidBodyMotion bodies(s, world, holds);
  const Points& at3 = bodies.positionsAt(3.0);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LT((at3[i] - world.robots[i].start).norm(), 0.01) << "robot " << i;
  }
  // Between two physics steps the position is linear in time.
  const Vector3 a = bodies.position(0, 2.999);
  const Vector3 b = bodies.position(0, 3.0);
  EXPECT_LT((bodies.position(0, 2.9995) - 0.5 * (a + b)).norm(), 1e-12);
  EXPECT_EQ(bodies.stats().physics_steps, 3000U);
  // More than the longest planning period + 1 s back: no longer kept.
  EXPECT_THROW((void)bodies.positionsAt(1.5), std::logic_error);
  EXPECT_NO_THROW((void)bodies.positionsAt(2.5));
}

TEST(RigidBodyLab, TheDynamicsKeyTakesTheStackVocabulary) {
  EXPECT_EQ(swap().simulation.dynamics, scenario::DynamicsKind::kRigidBody);
  EXPECT_THROW((void)scenario::loadScenario(YAML::Load("simulation: {dynamics: bullet}")), core::ConfigError);
}

}  // namespace
}  // namespace mrnav::lab
