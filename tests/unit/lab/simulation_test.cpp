#include "lab/simulation.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fake_planners.hpp"
#include "lab/experiment.hpp"
#include "lab/report.hpp"
#include "scenario/run_setup.hpp"

namespace mrnav::lab {
namespace {

using testing::factoryOf;

/// Two robots swapping head-on along x at 1 m/s, continuity 0 (fake planners); top-level keys
/// of `overrides` replace those of the base scenario.
scenario::Scenario swapScenario(const std::string& overrides = "{}") {
  YAML::Node node = YAML::Load(
      "name: swap\nduration: 20\nreplanning_period: 0.1\n"
      "workspace: {min: [-6, -6, 0], max: [6, 6, 3]}\n"
      "robots: {formation: list, list: [{start: [-3, 0, 1], goal: [3, 0, 1]}, {start: [3, 0, 1], "
      "goal: [-3, 0, 1]}],"
      " max_derivative: [1.0], continuity: 0}\n");
  const YAML::Node extra = YAML::Load(overrides);
  for (const auto& kv : extra) {
    node[kv.first.as<std::string>()] = kv.second;
  }
  return scenario::loadScenario(node);
}

/// Four robots in a generated forest (continuity 0, fake planners).
scenario::Scenario forestScenario() {
  return scenario::loadScenario(YAML::Load(
      "name: forest\nduration: 15\nseed: 5\n"
      "workspace: {min: [-8, -8, 0], max: [8, 8, 3]}\n"
      "obstacles: {kind: forest, robot_clearance: 0.5, forest: {forest_radius: 4, density: 0.2}}\n"
      "robots: {circle: {count: 4, radius: 6, height: 1.5, phase_deg: 20}, max_derivative: [2.0], "
      "continuity: 0}\n"
      "desired: {kind: shortest_path, grid_step: 0.5}"));
}

void expectSameOutcomes(const std::vector<metrics::RobotOutcome>& a, const std::vector<metrics::RobotOutcome>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].final_position, b[i].final_position);
    EXPECT_EQ(a[i].reached_goal, b[i].reached_goal);
    EXPECT_EQ(a[i].collided, b[i].collided);
    EXPECT_EQ(a[i].collision_duration_s, b[i].collision_duration_s);
    EXPECT_EQ(std::isnan(a[i].navigation_duration_s), std::isnan(b[i].navigation_duration_s));
    if (!std::isnan(a[i].navigation_duration_s)) {
      EXPECT_EQ(a[i].navigation_duration_s, b[i].navigation_duration_s);
    }
    EXPECT_EQ(a[i].planning_iterations, b[i].planning_iterations);
    EXPECT_EQ(a[i].planning_failures, b[i].planning_failures);
    EXPECT_EQ(a[i].path_length_m, b[i].path_length_m);
  }
}

void expectSameSamples(const std::vector<TrajectorySample>& a,
                       const std::vector<TrajectorySample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].robot, b[i].robot);
    EXPECT_EQ(a[i].t, b[i].t);
    EXPECT_EQ(a[i].position, b[i].position);
  }
}

TEST(Simulation, HeadOnSwapCollidesWithTheTrueShapesAndRobotsGoOn) {
  const scenario::Scenario s = swapScenario();
  const RunResult run = simulateRun(s, 0, factoryOf<testing::StraightPlanner>());
  EXPECT_EQ(run.end_reason, "all_at_goal");
  ASSERT_EQ(run.robots.size(), 2U);
  for (const metrics::RobotOutcome& o : run.robots) {
    EXPECT_TRUE(o.teammate_collision);
    EXPECT_FALSE(o.static_collision);
    // Closing at 2 m/s, overlapping while |dx| < 0.2 m: 0.2 s, sampled every 0.02 s.
    EXPECT_NEAR(o.collision_duration_s, 0.2, 0.021);
    EXPECT_TRUE(o.reached_goal) << "colliding robots continue";
    EXPECT_FALSE(o.success);
    EXPECT_NEAR(o.navigation_duration_s, 5.75, 0.021);
    EXPECT_EQ(o.planning_failures, 0U);
    EXPECT_EQ(o.planning_iterations, run.iterations);
  }
  EXPECT_NEAR(run.end_time_s, 5.8, 1e-9);
  EXPECT_EQ(run.planning.call_seconds.size(), 2 * run.iterations);
  ASSERT_EQ(run.planning.stages.size(), 2U);
  EXPECT_EQ(run.planning.stages[0].stage, "think");
  EXPECT_EQ(run.planning.stages[0].calls, 2 * run.iterations);
}

TEST(Simulation, ObstacleCollisionsAreCountedAndRecorded) {
  const scenario::Scenario s = swapScenario(
      "{obstacles: {kind: boxes, boxes: [{min: [-0.5, 1.5, 0], max: [0.5, 2.5, 3]}]},"
      " robots: {formation: list, list: [{start: [-3, 2, 1], goal: [3, 2, 1]}], max_derivative: "
      "[1.0], continuity: 0}}");
  const RunResult run = simulateRun(s, 0, factoryOf<testing::StraightPlanner>());
  ASSERT_EQ(run.robots.size(), 1U);
  EXPECT_TRUE(run.robots[0].static_collision);
  EXPECT_NEAR(run.robots[0].static_collision_duration_s, 1.2, 0.021);
  EXPECT_EQ(run.obstacle_boxes.size(), 2U * 2U * 6U);
  EXPECT_TRUE(run.prior_boxes.empty());
  EXPECT_TRUE(run.prior_is_obstacles);
}

TEST(Simulation, FailedPlansKeepThePreviousTrajectory) {
  const scenario::Scenario s = swapScenario();
  const RunResult run = simulateRun(s, 0, factoryOf<testing::SucceedOncePlanner>());
  for (const metrics::RobotOutcome& o : run.robots) {
    EXPECT_TRUE(o.reached_goal);
    EXPECT_EQ(o.planning_failures, o.planning_iterations - 1);
  }
  bool saw_failure_status = false;
  for (const auto& [name, count] : run.planning.status_counts) {
    saw_failure_status = saw_failure_status || (name == "optimization_failed" && count > 0);
  }
  EXPECT_TRUE(saw_failure_status);
}

TEST(Simulation, RobotsThatNeverPlanDeadlockAndTheRunEndsWhenSettled) {
  const scenario::Scenario s = swapScenario();
  const RunResult run = simulateRun(s, 0, factoryOf<testing::FailingPlanner>());
  EXPECT_EQ(run.end_reason, "settled");
  EXPECT_NEAR(run.end_time_s, 1.0, 1e-9) << "stationary for the 1 s stall window";
  for (const metrics::RobotOutcome& o : run.robots) {
    EXPECT_TRUE(o.deadlocked);
    EXPECT_TRUE(o.stalled);
    EXPECT_EQ(o.final_position, o.start);
    EXPECT_EQ(o.planning_failures, o.planning_iterations);
  }
}

TEST(Simulation, WithoutSettlingTheRunLastsItsDuration) {
  const scenario::Scenario s = swapScenario("{duration: 2.5, metrics: {stop_when_settled: false}}");
  const RunResult run = simulateRun(s, 0, factoryOf<testing::FailingPlanner>());
  EXPECT_EQ(run.end_reason, "duration");
  EXPECT_NEAR(run.end_time_s, 2.5, 1e-9);
  EXPECT_EQ(run.iterations, 25U);
  // Executed trajectories every replanning period, both ends included.
  EXPECT_EQ(run.executed.size(), 2U * 26U);
  EXPECT_NEAR(run.executed.back().t, 2.5, 1e-9);
}

TEST(Simulation, EveryRobotPlansFromTheSameSnapshot) {
  const scenario::Scenario s = forestScenario();
  auto log = std::make_shared<testing::SnapshotLog>();
  const scenario::PlannerFactory factory = [log](const planning::RobotTask& task) {
    return std::make_unique<testing::RecordingPlanner>(task, log);
  };
  const RunResult run = simulateRun(s, s.seed, factory);
  ASSERT_EQ(log->calls.size(), 4U);
  for (const auto& [id, calls] : log->calls) {
    ASSERT_EQ(calls.size(), run.iterations);
    for (std::size_t k = 0; k < calls.size(); ++k) {
      EXPECT_NEAR(calls[k].time, 0.1 * static_cast<double>(k), 1e-12);
      EXPECT_EQ(calls[k].has_previous, k > 0);
      if (calls[k].has_previous) {
        EXPECT_NEAR((calls[k].previous_start - calls[k].own).norm(), 0.0, 1e-9)
            << "previous plan re-based to now";
      }
      for (const auto& [other, position] : calls[k].others) {
        EXPECT_EQ(position, log->calls.at(other)[k].own)
            << "robot " << id << " sees robot " << other;
      }
    }
  }
}

TEST(Simulation, SameSeedSameRun) {
  const scenario::Scenario s = forestScenario();
  const RunResult a = simulateRun(s, 5, factoryOf<testing::StraightPlanner>());
  const RunResult b = simulateRun(s, 5, factoryOf<testing::StraightPlanner>());
  const RunResult c = simulateRun(s, 6, factoryOf<testing::StraightPlanner>());
  expectSameOutcomes(a.robots, b.robots);
  expectSameSamples(a.executed, b.executed);
  expectSameSamples(a.desired, b.desired);
  EXPECT_EQ(a.obstacle_boxes, b.obstacle_boxes);
  EXPECT_EQ(a.end_time_s, b.end_time_s);
  EXPECT_NE(a.obstacle_boxes, c.obstacle_boxes);
}

ExperimentResult experiment(unsigned jobs, std::size_t runs = 4) {
  ExperimentOptions options;
  options.runs = runs;
  options.seed = 20;
  options.jobs = jobs;
  return runExperiment(forestScenario(), options, factoryOf<testing::StraightPlanner>());
}

TEST(Experiment, ThreadCountDoesNotChangeResults) {
  const ExperimentResult one = experiment(1);
  const ExperimentResult two = experiment(2);
  EXPECT_EQ(one.jobs, 1U);
  EXPECT_EQ(two.jobs, 2U);
  ASSERT_EQ(one.runs.size(), two.runs.size());
  for (std::size_t r = 0; r < one.runs.size(); ++r) {
    SCOPED_TRACE(r);
    EXPECT_EQ(one.runs[r].index, r);
    EXPECT_EQ(one.runs[r].seed, 20U + r);
    EXPECT_EQ(two.runs[r].seed, 20U + r);
    expectSameOutcomes(one.runs[r].robots, two.runs[r].robots);
    expectSameSamples(one.runs[r].executed, two.runs[r].executed);
    EXPECT_EQ(one.runs[r].obstacle_boxes, two.runs[r].obstacle_boxes);
  }
  const Summary a = summarize(one);
  const Summary b = summarize(two);
  EXPECT_EQ(a.successes, b.successes);
  EXPECT_EQ(a.colliding_robots, b.colliding_robots);
  EXPECT_EQ(a.deadlocked_robots, b.deadlocked_robots);
  EXPECT_EQ(a.planning_iterations, b.planning_iterations);
  EXPECT_EQ(a.success_rate, b.success_rate);
  EXPECT_EQ(a.collision_rate, b.collision_rate);
  EXPECT_EQ(a.avg_navigation_duration_reached_s, b.avg_navigation_duration_reached_s);
  EXPECT_EQ(a.makespan_s, b.makespan_s);
}

TEST(Experiment, SummaryAggregatesOverRuns) {
  const ExperimentResult result = experiment(2, 3);
  const Summary s = summarize(result);
  EXPECT_EQ(s.runs, 3U);
  EXPECT_EQ(s.robots, 4U);
  EXPECT_EQ(s.robot_runs, 12U);
  std::size_t colliding = 0;
  std::size_t iterations = 0;
  for (const RunResult& run : result.runs) {
    const metrics::RunMetrics m = metrics::computeRunMetrics(run.robots);
    colliding += m.colliding;
    iterations += m.planning_iterations;
  }
  EXPECT_EQ(s.colliding_robots, colliding);
  EXPECT_DOUBLE_EQ(s.collision_rate, static_cast<double>(colliding) / 12.0);
  EXPECT_EQ(s.planning_iterations, iterations);
  EXPECT_DOUBLE_EQ(s.planning_fail_rate, 0.0);
  EXPECT_EQ(s.iterations_per_run.count, 3U);
  EXPECT_LE(s.p50_planning_ms, s.p99_planning_ms);
  EXPECT_LE(s.p99_planning_ms, s.max_planning_ms);
  ASSERT_EQ(s.stages.size(), 2U);
  EXPECT_EQ(s.stages[1].stage, "act");
}

TEST(Experiment, ReportsProgressAndRethrowsRunFailures) {
  ExperimentOptions options;
  options.runs = 3;
  options.jobs = 2;
  options.progress_interval_s = 0.05;
  std::size_t last_done = 0;
  options.on_progress = [&](const Progress& p) { last_done = p.runs_done; };
  (void)runExperiment(swapScenario(), options, factoryOf<testing::StraightPlanner>());
  EXPECT_EQ(last_done, 3U);

  const scenario::PlannerFactory broken =
      [](const planning::RobotTask&) -> std::unique_ptr<planning::Planner> {
    throw std::runtime_error("no planner today");
  };
  EXPECT_THROW((void)runExperiment(swapScenario(), options, broken), std::runtime_error);
}

TEST(Report, WritesSummaryAndCsvFiles) {
  const scenario::Scenario s = forestScenario();
  const ExperimentResult result = experiment(2, 2);
  const Summary summary = summarize(result);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mrnav_lab_report_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  writeResults(dir.string(), s, result, summary, ReportContext{"forest.yaml", 20, result.jobs});
  std::ifstream in(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"runs",
                          "robots",
                          "success_rate",
                          "collision_rate",
                          "deadlock_rate",
                          "static_collision_rate",
                          "dynamic_collision_rate",
                          "teammate_collision_rate",
                          "colliding_robots",
                          "deadlocked_robots",
                          "avg_collision_duration_s",
                          "avg_navigation_duration_s",
                          "makespan_s",
                          "planning_fail_rate",
                          "planning_iterations",
                          "avg_planning_ms",
                          "p50_planning_ms",
                          "p99_planning_ms",
                          "max_planning_ms",
                          "wall_time_s",
                          "stages",
                          "table4_3",
                          "per_run",
                          "per_robot"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["runs"], 2);
  EXPECT_EQ(j["per_robot"].size(), 8U);
  EXPECT_EQ(j["stages"][0]["stage"], "think");
  for (const char* file : {"robots.csv", "runs.csv", "trajectories.csv", "desired.csv",
                           "obstacles.csv", "scenario.yaml"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  }
  std::ifstream csv(dir / "trajectories.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "run,robot,t,x,y,z");
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) {
    ++rows;
  }
  EXPECT_EQ(rows, result.runs[0].executed.size() + result.runs[1].executed.size());
  // The effective scenario written next to the results loads again.
  EXPECT_NO_THROW((void)scenario::loadScenarioFile((dir / "scenario.yaml").string()));
  const std::string table = formatTable(s, summary);
  EXPECT_NE(table.find("# Deadlocks"), std::string::npos);
  EXPECT_NE(table.find("Avg. Comp. Time [ms]"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mrnav::lab

namespace mrnav::lab {
namespace {

TEST(AsynchronousSimulation, EachRobotPlansWithItsOwnPeriodAndPhase) {
  const scenario::Scenario s = swapScenario(
      "{metrics: {stop_when_settled: false}, duration: 6, simulation: {asynchrony: {enabled: "
      "true, period_min: 0.5, period_max: 1.5, phase: random, planning_duration: 0.05}}}");
  const RunResult a = simulateRun(s, 3, factoryOf<testing::FailingPlanner>());
  const RunResult b = simulateRun(s, 3, factoryOf<testing::FailingPlanner>());
  std::vector<std::vector<double>> starts(2);
  for (const PlanFailure& f : a.failures) {
    starts.at(f.robot).push_back(f.t);
  }
  for (const std::vector<double>& t : starts) {
    ASSERT_GE(t.size(), 3U);
    const double period = t[1] - t[0];
    EXPECT_GE(period, 0.5 - 1e-9);
    EXPECT_LE(period, 1.5 + 1e-9);
    EXPECT_LT(t[0], period + 1e-9) << "the phase lies in [0, period)";
    for (std::size_t k = 2; k < t.size(); ++k) {
      EXPECT_NEAR(t[k] - t[k - 1], period, 1e-9);
    }
  }
  EXPECT_NE(starts[0][1] - starts[0][0], starts[1][1] - starts[1][0]) << "periods are per robot";
  ASSERT_EQ(a.failures.size(), b.failures.size());
  for (std::size_t k = 0; k < a.failures.size(); ++k) {
    EXPECT_EQ(a.failures[k].t, b.failures[k].t) << "a seed fixes the schedule";
  }
  EXPECT_EQ(a.end_reason, "duration");
}

TEST(AsynchronousSimulation, APlanTakesEffectAPlanningDurationAfterItsStart) {
  // One straight plan per robot at phase 0 (asynchrony on, zero phases): the robots sit still
  // for d = 0.3 s, then fly at 1 m/s, so after 2 s they moved 1.7 m.
  const scenario::Scenario s = swapScenario(
      "{metrics: {stop_when_settled: false}, duration: 2, replanning_period: 0.5, simulation: "
      "{output_period: 0.1, asynchrony: {enabled: true, phase: zero, planning_duration: 0.3}}}");
  const RunResult run = simulateRun(s, 0, factoryOf<testing::StraightPlanner>());
  for (const TrajectorySample& sample : run.executed) {
    const double start_x = sample.robot == 0 ? -3.0 : 3.0;
    const double moved = std::abs(sample.position.x() - start_x);
    EXPECT_NEAR(moved, std::max(0.0, sample.t - 0.3), 1e-9) << "t=" << sample.t;
  }
}

TEST(AsynchronousSimulation, ADshtPlannerWithoutSignalsStaysBehindItsFirstPlanes) {
  // async_bvc with every signal lost and no bound U: H_ij(0) (the bisector x = 0) is never
  // discarded, so the swapping robots stop short of it: no collision, both deadlocked.
  scenario::Scenario s = swapScenario(
      "{metrics: {stop_when_settled: false}, duration: 12, replanning_period: 0.5, "
      "robots: {formation: list, list: [{start: [-3, 0, 1], goal: [3, 0, 1]}, {start: [3, 0.3, 1],"
      " goal: [-3, 0.3, 1]}], max_derivative: [3.4642, 8.6603], continuity: 1}, "
      "planner: {name: async_bvc}, "
      "simulation: {communication: {drop_probability: 1.0}, asynchrony: {enabled: true}}}");
  const RunResult run = simulateRun(s, 0, scenario::plannerFactory(s));
  ASSERT_TRUE(run.dsht.used);
  EXPECT_GT(run.dsht.signals_broadcast, 0U);
  EXPECT_EQ(run.dsht.signals_dropped, run.dsht.signals_broadcast + run.dsht.signals_repeated);
  for (const metrics::RobotOutcome& o : run.robots) {
    EXPECT_FALSE(o.collided);
    EXPECT_TRUE(o.deadlocked);
    EXPECT_LT(std::abs(o.final_position.x()), 3.0);
    EXPECT_GT(o.final_position.x() * o.start.x(), 0.0) << "still on its own side of x = 0";
  }
  // With U = 2 s the old planes expire without any message and both robots get through.
  s.simulation.dsht.max_success_interval = 2.0;
  const RunResult bounded = simulateRun(s, 0, scenario::plannerFactory(s));
  for (const metrics::RobotOutcome& o : bounded.robots) {
    EXPECT_FALSE(o.collided);
    EXPECT_TRUE(o.reached_goal);
  }
}

}  // namespace
}  // namespace mrnav::lab
