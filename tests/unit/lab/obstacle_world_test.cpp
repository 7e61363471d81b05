#include "lab/obstacle_world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "fake_planners.hpp"
#include "lab/simulation.hpp"
#include "scenario/run_setup.hpp"

namespace mrnav::lab {
namespace {

using detail::ObstacleWorld;
using planning::DynamicObstacleInput;

/// One robot creeping at 0.1 m/s from the origin towards -y (continuity 0) in an empty
/// workspace, with `extra` top-level keys.
scenario::Scenario hoverScenario(const std::string& extra) {
  YAML::Node node = YAML::Load(
      "name: hover\nduration: 6\nreplanning_period: 0.1\n"
      "workspace: {min: [-10, -10, 0], max: [10, 10, 4]}\n"
      "robots: {formation: list, list: [{start: [0, 0, 1], goal: [0, -5, 1]}], "
      "max_derivative: [0.1], continuity: 0}\n"
      "metrics: {stop_when_settled: false}\n");
  const YAML::Node more = YAML::Load(extra);
  for (const auto& kv : more) {
    node[kv.first.as<std::string>()] = kv.second;
  }
  return scenario::loadScenario(node);
}

/// One 1 m cube obstacle starting 4 m from the robot and flying through it at 2 m/s along +x
/// (goal attractive towards (4, 0, 1), not interactive).
const char* kOneObstacle =
    "dynamic_obstacles: {count: 1, size_min: [1, 1, 1], size_max: [1, 1, 1], "
    "spawn: {min: [-4, 0, 1], max: [-4, 0, 1]}, goals: {min: [4, 0, 1], max: [4, 0, 1]}, "
    "movements: [goal_attractive], desired_speed: 2.0, repulsion_strength: 0.0}";

TEST(ObstacleWorld, WithoutObstaclesItIsInactiveAndGivesTheRealMap) {
  const scenario::Scenario s = hoverScenario("{}");
  const scenario::RunSetup world = scenario::drawRun(s, 1);
  const ObstacleWorld w(s, world, DynamicObstacleInput::kPredicted);
  EXPECT_FALSE(w.active());
  EXPECT_FALSE(w.imperfectStaticMap());
  EXPECT_EQ(w.plannerMap(), world.obstacles.get());
}

TEST(ObstacleWorld, ObstaclesMoveWithTheSwarmAndTheirTrueBoxesFollow) {
  const scenario::Scenario s = hoverScenario(kOneObstacle);
  const scenario::RunSetup world = scenario::drawRun(s, 3);
  ObstacleWorld w(s, world, DynamicObstacleInput::kAsRobots);
  ASSERT_TRUE(w.active());
  ASSERT_EQ(w.trueBoxes().size(), 1u);
  const Vector3 v = w.swarm().states()[0].velocity;
  EXPECT_NEAR(v.norm(), 2.0, 1e-9);
  const Points robot{Vector3(0, 0, 1)};
  const Points still{Vector3::Zero()};
  w.advanceTo(0.5, robot, still);
  const geometry::AlignedBox b = w.trueBoxes()[0];
  const Vector3 center = (b.min() + b.max()) / 2.0;
  EXPECT_LT((center - (Vector3(-4, 0, 1) + 0.5 * v)).norm(), 1e-9);
  EXPECT_NEAR(w.speedCap(), s.dynamic_obstacles.max_speed, 0.0);
}

TEST(ObstacleWorld, PerfectSensingReportsTheTrueStateAsRobotsOrObstacles) {
  const scenario::Scenario s = hoverScenario(kOneObstacle);
  const scenario::RunSetup world = scenario::drawRun(s, 3);
  ObstacleWorld as_robots(s, world, DynamicObstacleInput::kAsRobots);
  planning::Snapshot a;
  as_robots.sense(0, a);
  ASSERT_EQ(a.robots.size(), 1u);
  EXPECT_TRUE(a.dynamic_obstacles.empty());
  EXPECT_EQ(a.robots[0].id.value, planning::kDynamicObstacleRobotIdBase);
  EXPECT_EQ(a.robots[0].shape, as_robots.trueBoxes()[0]);

  ObstacleWorld current(s, world, DynamicObstacleInput::kCurrentState);
  planning::Snapshot b;
  current.sense(0, b);
  ASSERT_EQ(b.dynamic_obstacles.size(), 1u);
  EXPECT_TRUE(b.robots.empty());
  const planning::DynamicObstacle& o = b.dynamic_obstacles[0];
  EXPECT_LT((o.position - Vector3(-4, 0, 1)).norm(), 1e-9);
  EXPECT_EQ(o.velocity, current.swarm().states()[0].velocity);
  EXPECT_EQ(o.shape.translated(o.position), current.trueBoxes()[0]);
  EXPECT_TRUE(o.behaviors.empty());
}

TEST(ObstacleWorld, ShapeNoiseIsFixedPerRobotAndStateNoiseIsFreshPerSensing) {
  const scenario::Scenario s = hoverScenario(
      std::string(kOneObstacle) +
      "\nsensing: {shape_noise_std: 0.3, noise_covariance: [0.2, 0.2, 0.2, 0.2, 0.2, 0.2]}");
  ASSERT_FALSE(s.sensing.perfect());
  const scenario::RunSetup world = scenario::drawRun(s, 3);
  ObstacleWorld w(s, world, DynamicObstacleInput::kCurrentState);
  planning::Snapshot first;
  planning::Snapshot second;
  w.sense(0, first);
  w.sense(0, second);
  const planning::DynamicObstacle& a = first.dynamic_obstacles.at(0);
  const planning::DynamicObstacle& b = second.dynamic_obstacles.at(0);
  EXPECT_EQ(a.shape, b.shape);                            // drawn once per robot and obstacle
  EXPECT_FALSE(a.shape == w.swarm().states()[0].shape);  // but not the true shape
  EXPECT_NE(a.position, b.position);                      // position noise drawn per sensing
  EXPECT_NE(a.velocity, b.velocity);
}

TEST(ObstacleWorld, InflationGrowsEveryHalfExtentOfTheSensedBoxOnly) {
  const scenario::Scenario s =
      hoverScenario(std::string(kOneObstacle) + "\nsensing: {obstacle_inflation: 0.5}");
  const scenario::RunSetup world = scenario::drawRun(s, 3);
  ObstacleWorld w(s, world, DynamicObstacleInput::kCurrentState);
  planning::Snapshot snapshot;
  w.sense(0, snapshot);
  const planning::DynamicObstacle& o = snapshot.dynamic_obstacles.at(0);
  // The true 1 m cube is sensed as a 2 m cube about the same centre; collisions use the truth.
  EXPECT_LT((o.shape.min() - Vector3::Constant(-1.0)).norm(), 1e-12);
  EXPECT_LT((o.shape.max() - Vector3::Constant(1.0)).norm(), 1e-12);
  EXPECT_LT((o.position - Vector3(-4, 0, 1)).norm(), 1e-9);
  const geometry::AlignedBox truth = w.trueBoxes()[0];
  EXPECT_NEAR(truth.max().x() - truth.min().x(), 1.0, 1e-12);
}

TEST(ObstacleWorld, NegativeOrNonFiniteInflationIsRejected) {
  EXPECT_THROW(hoverScenario("sensing: {obstacle_inflation: -0.1}"), core::ConfigError);
  EXPECT_THROW(hoverScenario("sensing: {obstacle_inflation: .inf}"), core::ConfigError);
}

TEST(ObstacleWorld, StateNoiseHasTheConfiguredCovariance) {
  std::mt19937_64 rng(11);
  const std::vector<double> covariance{0.04, 0.0, 0.25, 1.0, 0.0, 0.0};
  const int n = 20000;
  Vector3 sum_p2 = Vector3::Zero();
  Vector3 sum_v2 = Vector3::Zero();
  for (int k = 0; k < n; ++k) {
    Vector3 p = Vector3::Zero();
    Vector3 v = Vector3::Zero();
    detail::addStateNoise(covariance, rng, p, v);
    sum_p2 += p.cwiseProduct(p);
    sum_v2 += v.cwiseProduct(v);
  }
  EXPECT_NEAR(sum_p2.x() / n, 0.04, 0.004);
  EXPECT_EQ(sum_p2.y(), 0.0);
  EXPECT_NEAR(sum_p2.z() / n, 0.25, 0.02);
  EXPECT_NEAR(sum_v2.x() / n, 1.0, 0.06);
  EXPECT_EQ(sum_v2.y(), 0.0);
}

TEST(ObstacleWorld, StaticMapOperationsChangeOnlyThePlannersMap) {
  const scenario::Scenario s = hoverScenario(
      "obstacles: {kind: boxes, boxes: [{min: [2, 2, 0], max: [4, 4, 2]}], box_probability: 0.8}\n"
      "sensing: {static_map: [{kind: leak, probability: 1.0, repeat: 2}, "
      "{kind: increase_uncertainty}]}");
  const scenario::RunSetup world = scenario::drawRun(s, 5);
  const ObstacleWorld w(s, world, DynamicObstacleInput::kPredicted);
  ASSERT_TRUE(w.imperfectStaticMap());
  EXPECT_GT(w.plannerMap()->size(), world.obstacles->size());  // leaks only add
  for (const map::ObstacleBox& b : w.plannerMap()->boxes()) {
    EXPECT_GT(b.existence_probability, 0.5);
    EXPECT_LE(b.existence_probability, 0.8 + 1e-6);
  }
  for (const map::ObstacleBox& b : world.obstacles->boxes()) {
    EXPECT_NEAR(b.existence_probability, 0.8, 1e-6);  // the real map is untouched
  }
}

TEST(ObstacleWorld, DeletingCertainObstaclesKeepsThemAndUncertainOnesMayGo) {
  map::ObstacleMap real(0.5);
  real.addBox(geometry::AlignedBox(Vector3(0, 0, 0), Vector3(2, 2, 2)), 1.0);
  std::mt19937_64 rng(2);
  const map::ObstacleMap kept =
      detail::imperfectMap(real, {scenario::MapOperation{scenario::MapOperationKind::kDelete, 0.0, 1}},
                           geometry::AlignedBox(Vector3::Constant(-5), Vector3::Constant(5)), rng);
  EXPECT_EQ(kept.size(), real.size());
  map::ObstacleMap uncertain(0.5);
  uncertain.addBox(geometry::AlignedBox(Vector3(0, 0, 0), Vector3(2, 2, 2)), 0.55);
  const map::ObstacleMap thinned = detail::imperfectMap(
      uncertain, {scenario::MapOperation{scenario::MapOperationKind::kDelete, 0.0, 1}},
      geometry::AlignedBox(Vector3::Constant(-5), Vector3::Constant(5)), rng);
  EXPECT_LT(thinned.size(), uncertain.size());
}

TEST(ObstacleWorld, PredictingPlannersGetHypothesesFromTheObservationHistory) {
  const scenario::Scenario s = hoverScenario(std::string(kOneObstacle) + "\nsensing: {rate: 10.0}");
  const scenario::RunSetup world = scenario::drawRun(s, 4);
  ObstacleWorld w(s, world, DynamicObstacleInput::kPredicted);
  const Points robot{Vector3(0, 0, 1)};
  const Points still{Vector3::Zero()};
  planning::Snapshot before;
  w.advanceTo(0.0, robot, still);
  w.sense(0, before);
  ASSERT_EQ(before.dynamic_obstacles.size(), 1u);
  EXPECT_TRUE(before.dynamic_obstacles[0].behaviors.empty());  // one observation: nothing to fit
  for (int k = 1; k <= 10; ++k) {
    w.advanceTo(0.1 * k, robot, still);
  }
  EXPECT_EQ(w.observations(), 11u);  // t = 0, 0.1, ..., 1.0
  planning::Snapshot after;
  w.sense(0, after);
  const std::vector<planning::BehaviorHypothesis>& behaviors = after.dynamic_obstacles.at(0).behaviors;
  ASSERT_FALSE(behaviors.empty());
  double total = 0.0;
  for (const planning::BehaviorHypothesis& b : behaviors) {
    ASSERT_NE(b.movement, nullptr);
    total += b.probability;
  }
  EXPECT_NEAR(total, 1.0, 1e-6);
}

TEST(ObstacleWorld, ALabRunCountsDynamicCollisionsAndPlannersSeeTheObstacle) {
  const scenario::Scenario s = hoverScenario(kOneObstacle);
  const auto log = std::make_shared<testing::SnapshotLog>();
  const scenario::PlannerFactory factory = [log](const planning::RobotTask& task) {
    return std::make_unique<testing::RecordingPlanner>(task, log);
  };
  const RunResult r = simulateRun(s, scenario::drawRun(s, 4), factory);
  ASSERT_EQ(r.robots.size(), 1u);
  EXPECT_TRUE(r.robots[0].dynamic_collision);
  EXPECT_FALSE(r.robots[0].static_collision);
  EXPECT_FALSE(r.robots[0].success);
  EXPECT_NEAR(r.robots[0].dynamic_collision_duration_s, 1.2 / 2.0, 0.05);  // (1 + 0.2) m at 2 m/s
  ASSERT_FALSE(r.collision_events.empty());
  EXPECT_EQ(r.collision_events[0].kind, metrics::CollisionKind::kDynamicObstacle);
  EXPECT_EQ(r.collision_events[0].other, 0u);
  EXPECT_NEAR(r.collision_events[0].start_s, 3.4 / 2.0, 0.05);
  EXPECT_EQ(r.dynamic_obstacles, 1u);
  const std::vector<testing::SeenSnapshot>& calls = log->calls.at(0);
  ASSERT_FALSE(calls.empty());
  ASSERT_EQ(calls[0].others.count(planning::kDynamicObstacleRobotIdBase), 1u);
  EXPECT_LT((calls[0].others.at(planning::kDynamicObstacleRobotIdBase) - Vector3(-4, 0, 1)).norm(), 1e-9);
}

TEST(RunSetup, RobotShapesAndCirclePhaseAreDrawnPerRun) {
  const scenario::Scenario s = scenario::loadScenario(YAML::Load(
      "workspace: {min: [-25, -25, 0], max: [25, 25, 6]}\n"
      "robots: {circle: {count: 4, radius: 21.5, height: 2.5, random_phase: true}, "
      "shape: {size: [0.2, 0.2, 0.2], size_max: [0.3, 0.3, 0.3]}}"));
  const scenario::RunSetup a = scenario::drawRun(s, 1);
  const scenario::RunSetup b = scenario::drawRun(s, 2);
  EXPECT_NE(a.robots[0].start, b.robots[0].start);
  for (const scenario::RobotSetup& r : a.robots) {
    EXPECT_NEAR((r.start - Vector3(0, 0, 2.5)).norm(), 21.5, 1e-9);
    EXPECT_LT((r.start + r.goal - Vector3(0, 0, 5.0)).norm(), 1e-9);  // antipodal
    const Vector3 size = r.task.shape.max() - r.task.shape.min();
    EXPECT_TRUE((size.array() >= 0.2).all() && (size.array() <= 0.3).all());
  }
  EXPECT_FALSE(a.robots[0].task.shape == a.robots[1].task.shape);
  const double spacing = std::atan2(a.robots[1].start.y(), a.robots[1].start.x()) -
                         std::atan2(a.robots[0].start.y(), a.robots[0].start.x());
  EXPECT_NEAR(std::remainder(spacing, 2.0 * 3.14159265358979323846), 3.14159265358979323846 / 2.0, 1e-9);
}

}  // namespace
}  // namespace mrnav::lab
