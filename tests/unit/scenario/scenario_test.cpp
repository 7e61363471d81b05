#include "scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "map/obstacle_map.hpp"
#include "scenario/desired.hpp"
#include "scenario/run_setup.hpp"
#include "search/grid_path.hpp"
#include "shipped_scenarios.hpp"

namespace mrnav::scenario {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<std::string> violationsOf(const std::string& yaml) {
  try {
    (void)loadScenario(YAML::Load(yaml));
  } catch (const core::ConfigError& e) {
    return e.violations();
  }
  return {};
}

bool mentions(const std::vector<std::string>& violations, const std::string& text) {
  for (const auto& v : violations) {
    if (v.find(text) != std::string::npos) {
      return true;
    }
  }
  return false;
}

std::string joined(const std::vector<std::string>& violations) {
  std::string s;
  for (const auto& v : violations) {
    s += v + "\n";
  }
  return s;
}

TEST(ScenarioLoading, DefaultsDescribeTheDissertationSetup) {
  const Scenario s = loadScenario(YAML::Load("name: x"));
  EXPECT_EQ(s.robotCount(), 32U);
  EXPECT_DOUBLE_EQ(s.robots.circle.radius, 20.0);
  EXPECT_DOUBLE_EQ(s.replanning_period, 0.1);
  EXPECT_EQ(s.workspace.min, Vector3(-25, -25, 0));
  EXPECT_EQ(s.workspace.max, Vector3(25, 25, 5));
  EXPECT_EQ(s.prior_map.kind, MapKind::kSame);
  EXPECT_DOUBLE_EQ(s.metrics.goal_reach_distance, 0.25);
  EXPECT_DOUBLE_EQ(s.metrics.deadlock_window, 1.0);
  EXPECT_DOUBLE_EQ(s.metrics.deadlock_distance, 0.01);
  EXPECT_DOUBLE_EQ(s.desiredSpeed(), 3.67);
}

TEST(ScenarioLoading, RejectsUnknownKeysWithDottedPath) {
  const auto v =
      violationsOf("robots: {colour: red}\nobstacles: {forest: {treez: 3}}\nplanner: {fancy: {}}");
  EXPECT_TRUE(mentions(v, "robots.colour: unknown key")) << joined(v);
  EXPECT_TRUE(mentions(v, "obstacles.forest.treez: unknown key")) << joined(v);
  EXPECT_TRUE(mentions(v, "planner.fancy: unknown key")) << joined(v);
}

TEST(ScenarioLoading, ReportsEveryInvalidValueWithItsKey) {
  const auto v = violationsOf(
      "duration: -1\nrobots: {circle: {count: 0}, max_derivative: [3, -1]}\n"
      "desired: {grid_step: 0}\nmetrics: {goal_reach_distance: 0}\nsimulation: "
      "{collision_sample_distance: 0}");
  EXPECT_TRUE(mentions(v, "duration: must be > 0")) << joined(v);
  EXPECT_TRUE(mentions(v, "robots.circle.count: must be >= 1")) << joined(v);
  EXPECT_TRUE(mentions(v, "robots.max_derivative[1]: must be > 0")) << joined(v);
  EXPECT_TRUE(mentions(v, "desired.grid_step: must be > 0")) << joined(v);
  EXPECT_TRUE(mentions(v, "metrics.goal_reach_distance: must be > 0")) << joined(v);
  EXPECT_TRUE(mentions(v, "simulation.collision_sample_distance: must be > 0")) << joined(v);
}

TEST(ScenarioLoading, RejectsWrongTypesAndUnknownEnumValues) {
  const auto v = violationsOf(
      "seed: abc\nobstacles: {kind: jungle}\ndesired: {kind: curvy}");
  EXPECT_TRUE(mentions(v, "seed: cannot be read")) << joined(v);
  EXPECT_TRUE(mentions(v, "obstacles.kind: unknown value 'jungle'")) << joined(v);
  EXPECT_TRUE(mentions(v, "desired.kind: unknown value 'curvy'")) << joined(v);
}

TEST(ScenarioLoading, PlannerSectionsMustBeMaps) {
  const auto v = violationsOf("planner: {rlss: 3}");
  EXPECT_TRUE(mentions(v, "planner.rlss: must be a map")) << joined(v);
}

TEST(ScenarioLoading, KeepsPlannerSectionsVerbatim) {
  const Scenario s = loadScenario(
      YAML::Load("planner: {name: ebvc, rlss: {search_step: 0.5}, ebvc: {horizon_steps: 7}}"));
  EXPECT_EQ(s.planner.name, "ebvc");
  EXPECT_DOUBLE_EQ(s.planner.params("rlss")["search_step"].as<double>(), 0.5);
  EXPECT_EQ(s.planner.params("ebvc")["horizon_steps"].as<int>(), 7);
}

TEST(ScenarioLoading, SameIsOnlyAPriorMapKind) {
  const auto v = violationsOf("obstacles: {kind: same}");
  EXPECT_TRUE(mentions(v, "obstacles.kind: 'same' is only valid for prior_map")) << joined(v);
}

TEST(ScenarioLoading, OctomapNeedsAnExistingBtOrOtFile) {
  EXPECT_TRUE(mentions(violationsOf("obstacles: {kind: octomap}"), "obstacles.file: must name"));
  EXPECT_TRUE(mentions(violationsOf("obstacles: {kind: octomap, file: map.png}"),
                       "obstacles.file: must end in .bt or .ot"));
  EXPECT_TRUE(mentions(violationsOf("prior_map: {kind: octomap, file: missing.bt}"),
                       "prior_map.file: no such file"));
}

TEST(ScenarioLoading, RejectsRobotsOutsideTheWorkspaceOrOverlapping) {
  const auto outside = violationsOf("robots: {circle: {count: 4, radius: 30}}");
  EXPECT_TRUE(mentions(outside, "leaves the workspace")) << joined(outside);
  const auto overlap = violationsOf(
      "robots: {formation: list, list: [{start: [0, 0, 1], goal: [3, 0, 1]}, {start: [0.1, 0, 1], "
      "goal: [-3, 0, 1]}]}");
  EXPECT_TRUE(mentions(overlap, "robots.list[1].start: overlaps the start of robot 0"))
      << joined(overlap);
  EXPECT_TRUE(mentions(violationsOf("robots: {formation: list}"),
                       "robots.list: must hold at least one robot"));
}

TEST(ScenarioLoading, GeneratorWorkspacesFollowTheScenarioUnlessGiven) {
  const Scenario s = loadScenario(
      YAML::Load("workspace: {min: [-8, -8, 0], max: [8, 8, 3]}\n"
                 "obstacles: {kind: forest, forest: {forest_radius: 3}}\n"
                 "prior_map: {kind: maze, maze: {workspace_min: [-9, -9, 0], cell_count: 2}}\n"
                 "robots: {circle: {count: 2, radius: 6, height: 1}}"));
  EXPECT_EQ(s.obstacles.forest.workspace_min, Vector3(-8, -8, 0));
  EXPECT_EQ(s.obstacles.forest.workspace_max, Vector3(8, 8, 3));
  EXPECT_EQ(s.prior_map.maze.workspace_min, Vector3(-9, -9, 0));
  EXPECT_EQ(s.prior_map.maze.workspace_max, Vector3(8, 8, 3));
}

TEST(ScenarioLoading, DescribeRoundTrips) {
  const Scenario s = loadScenario(
      YAML::Load("name: rt\nseed: 7\nrobots: {circle: {count: 5, radius: 10}, continuity: 2}\n"
                 "obstacles: {kind: boxes, boxes: [{min: [0, 0, 0], max: [1, 1, 1]}]}\nplanner: "
                 "{rlss: {search_step: 0.5}}"));
  const Scenario back = loadScenario(scenarioToYaml(s));
  EXPECT_EQ(describeScenario(back), describeScenario(s));
  EXPECT_EQ(back.seed, 7U);
  EXPECT_EQ(back.robots.continuity, 2);
  ASSERT_EQ(back.obstacles.boxes.size(), 1U);
  EXPECT_DOUBLE_EQ(back.planner.params("rlss")["search_step"].as<double>(), 0.5);
}

TEST(CircleFormation, RobotsAreEvenlySpacedWithAntipodalGoals) {
  const Scenario s = loadScenario(YAML::Load(
      "robots: {circle: {count: 32, radius: 20, height: 2.5, center_xy: [1, -2], phase_deg: 30}}"));
  const auto ends = s.endpoints();
  ASSERT_EQ(ends.size(), 32U);
  const Vector3 center(1, -2, 2.5);
  for (std::size_t i = 0; i < ends.size(); ++i) {
    EXPECT_NEAR((ends[i].start - center).norm(), 20.0, 1e-9);
    EXPECT_NEAR(ends[i].start.z(), 2.5, 1e-12);
    EXPECT_NEAR((ends[i].start + ends[i].goal - 2.0 * center).norm(), 0.0, 1e-9)
        << "goal is antipodal";
    const double angle = std::atan2(ends[i].start.y() - center.y(), ends[i].start.x() - center.x());
    const double expected = 30.0 * kPi / 180.0 + 2.0 * kPi * static_cast<double>(i) / 32.0;
    EXPECT_NEAR(std::remainder(angle - expected, 2.0 * kPi), 0.0, 1e-9);
  }
  const double chord = (ends[1].start - ends[0].start).norm();
  EXPECT_NEAR(chord, 2.0 * 20.0 * std::sin(kPi / 32.0), 1e-9);
}

TEST(DesiredTrajectory, StraightLineLastsLengthOverSpeed) {
  const map::ObstacleMap empty(0.5);
  DesiredConfig config;
  const geometry::AlignedBox shape =
      geometry::AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));
  const geometry::AlignedBox workspace(Vector3(-25, -25, 0), Vector3(25, 25, 5));
  const Vector3 start(20, 0, 2.5);
  const Vector3 goal(-20, 0, 2.5);
  const DesiredPath d = desiredPath(empty, start, goal, shape, workspace, config, 3.67);
  EXPECT_FALSE(d.fallback);
  EXPECT_NEAR(d.trajectory.duration(), 40.0 / 3.67, 1e-12);
  EXPECT_NEAR((d.trajectory.eval(0.0) - start).norm(), 0.0, 1e-12);
  EXPECT_NEAR((d.trajectory.eval(d.trajectory.duration()) - goal).norm(), 0.0, 1e-12);
  EXPECT_NEAR((d.trajectory.eval(0.5 * d.trajectory.duration()) - Vector3(0, 0, 2.5)).norm(), 0.0,
              1e-9);
  EXPECT_NEAR(d.trajectory.derivative(1.0, 1).norm(), 3.67, 1e-9);
}

TEST(DesiredTrajectory, ShortestPathOnAnEmptyPriorIsStraight) {
  const map::ObstacleMap empty(0.5);
  DesiredConfig config;
  config.kind = DesiredKind::kShortestPath;
  const geometry::AlignedBox shape =
      geometry::AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));
  const geometry::AlignedBox workspace(Vector3(-25, -25, 0), Vector3(25, 25, 5));
  const DesiredPath d = desiredPath(empty, Vector3(19.6, 3.9, 2.5), Vector3(-19.6, -3.9, 2.5),
                                    shape, workspace, config, 2.0);
  ASSERT_EQ(d.waypoints.size(), 2U);
  EXPECT_EQ(d.trajectory.size(), 1U);
}

TEST(DesiredTrajectory, ShortestPathAvoidsPriorObstaclesAndIsTimedByLength) {
  map::ObstacleMap prior(0.5);
  prior.addBox(geometry::AlignedBox(Vector3(-0.5, -3.0, 0.0), Vector3(0.5, 3.0, 5.0)));
  DesiredConfig config;
  config.kind = DesiredKind::kShortestPath;
  config.grid_step = 0.5;
  const geometry::AlignedBox shape =
      geometry::AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));
  const geometry::AlignedBox workspace(Vector3(-10, -10, 0), Vector3(10, 10, 5));
  const Vector3 start(-5, 0, 2.5);
  const Vector3 goal(5, 0, 2.5);
  const DesiredPath d = desiredPath(prior, start, goal, shape, workspace, config, 2.0);
  EXPECT_FALSE(d.fallback);
  ASSERT_GT(d.waypoints.size(), 2U);
  double length = 0.0;
  for (std::size_t i = 1; i < d.waypoints.size(); ++i) {
    EXPECT_TRUE(search::sweepFree(prior, shape, d.waypoints[i - 1], d.waypoints[i]));
    length += (d.waypoints[i] - d.waypoints[i - 1]).norm();
  }
  EXPECT_GT(length, 10.0);
  EXPECT_NEAR(d.trajectory.duration(), length / 2.0, 1e-9);
  EXPECT_EQ(d.waypoints.front(), start);
  EXPECT_EQ(d.waypoints.back(), goal);
  // Sampled desired positions never touch the obstacle.
  for (int k = 0; k <= 200; ++k) {
    const Vector3 p = d.trajectory.eval(d.trajectory.duration() * k / 200.0);
    EXPECT_FALSE(prior.anyIntersecting(shape.translated(p)));
  }

  config.shortcut = true;
  const DesiredPath shortcut = desiredPath(prior, start, goal, shape, workspace, config, 2.0);
  EXPECT_LE(shortcut.waypoints.size(), d.waypoints.size());
  EXPECT_LE(shortcut.trajectory.duration(), d.trajectory.duration() + 1e-9);
}

TEST(DesiredTrajectory, FallsBackToStraightWhenNoPathExists) {
  map::ObstacleMap prior(0.5);
  prior.addBox(geometry::AlignedBox(Vector3(-0.5, -10.0, 0.0), Vector3(0.5, 10.0, 5.0)));
  DesiredConfig config;
  config.kind = DesiredKind::kShortestPath;
  config.grid_step = 1.0;
  const geometry::AlignedBox shape =
      geometry::AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));
  const geometry::AlignedBox workspace(Vector3(-10, -10, 0), Vector3(10, 10, 5));
  const DesiredPath d =
      desiredPath(prior, Vector3(-5, 0, 2.5), Vector3(5, 0, 2.5), shape, workspace, config, 2.0);
  EXPECT_TRUE(d.fallback);
  EXPECT_EQ(d.waypoints.size(), 2U);
}

TEST(DesiredTrajectory, PolylineSkipsZeroLengthPiecesAndHoldsASinglePoint) {
  const auto t =
      polylineTrajectory(Points{Vector3(0, 0, 0), Vector3(0, 0, 0), Vector3(1, 0, 0)}, 0.5);
  EXPECT_EQ(t.size(), 1U);
  EXPECT_NEAR(t.duration(), 2.0, 1e-12);
  const auto hold = polylineTrajectory(Points{Vector3(1, 2, 3)}, 1.0);
  EXPECT_NEAR(hold.duration(), kHoldDuration, 1e-12);
  EXPECT_EQ(hold.eval(0.3), Vector3(1, 2, 3));
  EXPECT_THROW((void)polylineTrajectory(Points{}, 1.0), std::invalid_argument);
  EXPECT_THROW((void)polylineTrajectory(Points{Vector3::Zero()}, 0.0), std::invalid_argument);
}

TEST(RunSetup, BuildsTasksFromTheScenario) {
  const Scenario s = loadScenario(
      YAML::Load("workspace: {min: [-6, -6, 0], max: [6, 6, 3]}\n"
                 "obstacles: {kind: boxes, boxes: [{min: [-0.5, -0.5, 0], max: [0.5, 0.5, 3]}]}\n"
                 "prior_map: {kind: empty}\n"
                 "robots: {circle: {count: 3, radius: 4, height: 1.5}, continuity: 2, "
                 "max_derivative: [2, 3, 4],"
                 " shape: {size: [0.3, 0.2, 0.1]}}\n"
                 "desired: {kind: shortest_path, speed: 1.5}"));
  const RunSetup w = drawRun(s, 11);
  EXPECT_EQ(w.seed, 11U);
  EXPECT_FALSE(w.prior_is_obstacles);
  EXPECT_EQ(w.prior->size(), 0U);
  EXPECT_EQ(w.obstacles->size(), 2U * 2U * 6U);
  ASSERT_EQ(w.robots.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    const RobotSetup& r = w.robots[i];
    EXPECT_EQ(r.task.id.value, i);
    EXPECT_EQ(r.task.continuity, 2);
    EXPECT_EQ(r.task.max_derivative, (std::vector<double>{2, 3, 4}));
    EXPECT_EQ(r.task.shape.size(), Vector3(0.3, 0.2, 0.1));
    EXPECT_NEAR((r.task.desired.eval(0.0) - r.start).norm(), 0.0, 1e-12);
    EXPECT_NEAR((r.task.desired.eval(r.task.desired.duration()) - r.goal).norm(), 0.0, 1e-12);
    EXPECT_NEAR(r.task.desired.duration(), 8.0 / 1.5, 1e-9) << "empty prior: straight lines";
  }
}

TEST(RunSetup, SameSeedSameWorld) {
  const Scenario s = loadScenario(YAML::Load(
      "workspace: {min: [-8, -8, 0], max: [8, 8, 3]}\n"
      "obstacles: {kind: forest, robot_clearance: 0.5, forest: {forest_radius: 4, density: 0.15}}\n"
      "robots: {circle: {count: 4, radius: 6, height: 1.5}}\ndesired: {kind: shortest_path, "
      "grid_step: 0.5}"));
  const RunSetup a = drawRun(s, 3);
  const RunSetup b = drawRun(s, 3);
  const RunSetup c = drawRun(s, 4);
  EXPECT_EQ(a.obstacles->boxes(), b.obstacles->boxes());
  EXPECT_NE(a.obstacles->boxes(), c.obstacles->boxes());
  EXPECT_TRUE(a.prior_is_obstacles);
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    EXPECT_EQ(a.robots[i].desired_waypoints, b.robots[i].desired_waypoints);
    EXPECT_FALSE(a.robots[i].desired_fallback);
    for (const Vector3& p : {a.robots[i].start, a.robots[i].goal}) {
      EXPECT_FALSE(a.obstacles->anyIntersecting(
          geometry::AlignedBox::fromCenterSize(p, Vector3::Constant(1.0))));
    }
  }
}

using testing::shippedScenarios;

TEST(ShippedScenarios, EveryFileLoads) {
  const auto files = shippedScenarios();
  EXPECT_GE(files.size(), 15U);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    // Deployment scenarios carry a `stack` section for the stack's launcher.
    EXPECT_NO_THROW((void)loadScenarioFile(file.string(), {"stack"}));
  }
}

TEST(CircleFormation, StartJitterIsSeededSmallAndLeavesGoalsExact) {
  Scenario s;
  s.robots.circle.count = 8;
  s.obstacles.kind = MapKind::kEmpty;
  s.prior_map.kind = MapKind::kSame;
  const RunSetup exact = drawRun(s, 0);
  s.robots.circle.start_jitter = 0.001;
  const RunSetup a = drawRun(s, 5);
  const RunSetup b = drawRun(s, 5);
  const RunSetup c = drawRun(s, 6);
  bool differs = false;
  for (std::size_t i = 0; i < exact.robots.size(); ++i) {
    const Vector3 d = a.robots[i].start - exact.robots[i].start;
    EXPECT_LE(d.cwiseAbs().maxCoeff(), 0.001);
    EXPECT_GT(d.norm(), 0.0);
    EXPECT_EQ(d.z(), 0.0);
    EXPECT_EQ(a.robots[i].start, b.robots[i].start);
    EXPECT_EQ(a.robots[i].goal, exact.robots[i].goal);
    differs = differs || a.robots[i].start != c.robots[i].start;
  }
  EXPECT_TRUE(differs);
  EXPECT_TRUE(mentions(violationsOf("robots: {circle: {start_jitter: 0.5}}"),
                       "robots.circle.start_jitter"));
}

TEST(ScenarioOverrides, SetNestedKeysCreatingMissingMaps) {
  YAML::Node root = YAML::Load("seed: 3\nplanner: {name: rlss}\n");
  applyOverride(root, "seed=7");
  applyOverride(root, "planner.rlss.braking_reserve=false");
  applyOverride(root, "planner.rlss.energy_weights=[1.0, 2.0]");
  EXPECT_EQ(root["seed"].as<int>(), 7);
  EXPECT_EQ(root["planner"]["name"].as<std::string>(), "rlss");
  EXPECT_FALSE(root["planner"]["rlss"]["braking_reserve"].as<bool>());
  EXPECT_EQ(root["planner"]["rlss"]["energy_weights"].size(), 2U);
  const Scenario s = loadScenario(root);
  EXPECT_EQ(s.seed, 7U);
  EXPECT_FALSE(s.planner.params("rlss")["braking_reserve"].as<bool>());
}

TEST(ScenarioOverrides, MalformedAssignmentsNameThemselves) {
  for (const char* bad : {"seed", "a..b=1", ".a=1", "seed.x=1", "planner.rlss=[1", "=3"}) {
    YAML::Node root = YAML::Load("seed: 3\nplanner: {name: rlss}\n");
    try {
      applyOverride(root, bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const core::ConfigError& e) {
      EXPECT_TRUE(mentions(e.violations(), std::string("override '") + bad + "'")) << bad;
    }
  }
}

TEST(ScenarioLoading, ExtensionSectionsAreKeptVerbatim) {
  const YAML::Node node = YAML::Load("name: x\nstack: {world: {step_s: 0.01}}");
  EXPECT_THROW((void)loadScenario(node), core::ConfigError);
  const Scenario s = loadScenario(node, ".", {"stack"});
  ASSERT_EQ(s.extensions.count("stack"), 1U);
  EXPECT_DOUBLE_EQ(s.extensions.at("stack")["world"]["step_s"].as<double>(), 0.01);
  EXPECT_DOUBLE_EQ(scenarioToYaml(s)["stack"]["world"]["step_s"].as<double>(), 0.01);
}

TEST(ShippedScenarios, TableFilesMatchTheDissertation) {
  const std::filesystem::path dir =
      std::filesystem::path(MRNAV_TEST_DATA_DIR) / ".." / ".." / "deploy" / "scenarios" / "rlss";
  const MapKind maps[] = {MapKind::kEmpty,  MapKind::kEmpty,  MapKind::kForest, MapKind::kForest,
                          MapKind::kForest, MapKind::kForest, MapKind::kMaze,   MapKind::kMaze,
                          MapKind::kMaze,   MapKind::kMaze};
  const MapKind priors[] = {MapKind::kSame,  MapKind::kSame,  MapKind::kSame, MapKind::kSame,
                            MapKind::kEmpty, MapKind::kEmpty, MapKind::kSame, MapKind::kSame,
                            MapKind::kEmpty, MapKind::kEmpty};
  for (int n = 1; n <= 10; ++n) {
    SCOPED_TRACE(n);
    const Scenario s =
        loadScenarioFile((dir / ("table4_3_exp" + std::to_string(n) + ".yaml")).string());
    EXPECT_EQ(s.robotCount(), 32U);
    EXPECT_DOUBLE_EQ(s.robots.circle.radius, 20.0);
    EXPECT_EQ(s.obstacles.kind, maps[n - 1]);
    EXPECT_EQ(s.prior_map.kind, priors[n - 1]);
    EXPECT_EQ(s.robots.continuity, n % 2 == 1 ? 1 : 2);
    EXPECT_EQ(s.desired.kind, DesiredKind::kShortestPath);
  }
  for (const char* variant : {"full", "no_pref", "no_prepend", "neither"}) {
    SCOPED_TRACE(variant);
    const Scenario s =
        loadScenarioFile((dir / (std::string("table4_2_") + variant + ".yaml")).string());
    EXPECT_EQ(s.obstacles.kind, MapKind::kMaze);
    EXPECT_EQ(s.desired.kind, DesiredKind::kStraight);
    EXPECT_EQ(s.robots.continuity, 1);
  }
}

TEST(ShippedScenarios, BadScenarioIsRejected) {
  const std::string file = std::string(MRNAV_TEST_DATA_DIR) + "/scenarios/lab_bad.yaml";
  try {
    (void)loadScenarioFile(file);
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_TRUE(mentions(e.violations(), "robots.colour: unknown key")) << e.what();
  }
}

TEST(PlanningSchedule, SynchronizedWithoutAsynchrony) {
  const Scenario s = loadScenario(YAML::Load("name: x\nreplanning_period: 0.5"));
  const PlanningSchedule schedule = drawPlanningSchedule(s, 7);
  ASSERT_EQ(schedule.period.size(), s.robotCount());
  for (std::size_t i = 0; i < s.robotCount(); ++i) {
    EXPECT_DOUBLE_EQ(schedule.period[i], 0.5);
    EXPECT_DOUBLE_EQ(schedule.phase[i], 0.0);
  }
}

TEST(PlanningSchedule, RandomPhasesArePerSeedAndInsideThePeriod) {
  const Scenario s = loadScenario(YAML::Load(
      "name: x\nreplanning_period: 1.0\nsimulation: {asynchrony: {enabled: true, period_min: 0.8, "
      "period_max: 1.2, phase: random, planning_duration: 0.1}}"));
  const PlanningSchedule a = drawPlanningSchedule(s, 3);
  const PlanningSchedule b = drawPlanningSchedule(s, 3);
  const PlanningSchedule c = drawPlanningSchedule(s, 4);
  EXPECT_EQ(a.period, b.period);  // the lab and every stack process draw the same schedule
  EXPECT_EQ(a.phase, b.phase);
  EXPECT_NE(a.phase, c.phase);
  for (std::size_t i = 0; i < s.robotCount(); ++i) {
    EXPECT_GE(a.period[i], 0.8);
    EXPECT_LE(a.period[i], 1.2);
    EXPECT_GE(a.phase[i], 0.0);
    EXPECT_LT(a.phase[i], a.period[i]);
  }
  EXPECT_NE(*std::min_element(a.phase.begin(), a.phase.end()), *std::max_element(a.phase.begin(), a.phase.end()));
}

}  // namespace
}  // namespace mrnav::scenario
