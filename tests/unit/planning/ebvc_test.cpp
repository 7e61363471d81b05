#include "planning/bvc/ebvc_planner.hpp"

#include "map/obstacle_map.hpp"
#include "planner_conformance.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

namespace mrnav::planning::bvc {
namespace {


constexpr double kTol = 1e-5;

splines::PiecewiseBezier straightLine(const Vector3& from, const Vector3& to, double speed) {
  const double duration = std::max((to - from).norm() / speed, 0.1);
  return splines::PiecewiseBezier({splines::Bezier(Points{from, to}, duration)});
}

RobotTask makeTask(std::uint32_t id, const Vector3& start, const Vector3& goal, int continuity) {
  RobotTask task;
  task.id = RobotId{id};
  task.continuity = continuity;
  task.desired = straightLine(start, goal, 2.0);
  return task;
}

// A snapshot of a robot at rest at `p` with no neighbours.
Snapshot restingAt(const Vector3& p, int continuity, double time = 0.0) {
  Snapshot s;
  s.time = time;
  s.state.assign(static_cast<std::size_t>(continuity) + 1, Vector3::Zero());
  s.state[0] = p;
  return s;
}

SensedRobot sensed(std::uint32_t id, const RobotTask& task, const Vector3& p) {
  return SensedRobot{RobotId{id}, task.shape.translated(p), p};
}

std::vector<Vector3> stateOf(const splines::PiecewiseBezier& traj, double t, int continuity) {
  std::vector<Vector3> state;
  for (int k = 0; k <= continuity; ++k) {
    state.push_back(traj.derivative(t, k));
  }
  return state;
}

double robotRadius() { return 0.5 * std::sqrt(3.0) * 0.2; }

// The buffered Voronoi cell of Sec. 4.6.3.1 computed independently of the planner for a robot
// centred at `self` (0.2 m cube): bisector of the sphere centres moved towards the robot by half
// the sum of the radii.
std::vector<geometry::Hyperplane> referenceCell(const Vector3& self, const Points& others,
                                                double other_radius = robotRadius()) {
  std::vector<geometry::Hyperplane> faces;
  for (const auto& o : others) {
    const Vector3 n = (o - self).normalized();
    faces.emplace_back(n, -n.dot(0.5 * (self + o)) + 0.5 * (robotRadius() + other_radius));
  }
  return faces;
}

// ---------------------------------------------------------------------------------------------
// Configuration

TEST(EbvcConfig, DefaultsAreTheDissertationValues) {
  const EbvcConfig c;
  EXPECT_EQ(c.horizon_steps, 50);
  EXPECT_DOUBLE_EQ(c.time_step, 0.1);
  EXPECT_DOUBLE_EQ(c.first_goal_weight, 120.0);
  EXPECT_DOUBLE_EQ(c.goal_weight, 20.0);
  EXPECT_DOUBLE_EQ(c.input_weight, 1.0);
  EXPECT_DOUBLE_EQ(c.obstacle_check_distance, 2.0);
  EXPECT_DOUBLE_EQ(c.robot_check_distance, 2.0);
  EXPECT_NEAR(c.axis_limit_fraction * std::sqrt(3.0), 1.0, 1e-15);
  EXPECT_NO_THROW(core::validateConfig(c));
}

TEST(EbvcConfig, ValidateReportsEveryViolationWithItsPath) {
  EbvcConfig c;
  c.horizon_steps = 0;
  c.time_step = -0.1;
  c.input_weight = 0.0;
  c.robot_check_distance = -1.0;
  c.axis_limit_fraction = 1.5;
  try {
    core::validateConfig(c, "planner.ebvc");
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    ASSERT_EQ(e.violations().size(), 5U) << e.what();
    EXPECT_EQ(e.violations()[0], "planner.ebvc.horizon_steps: must be in [1, 10000], got 0");
  }
}

TEST(EbvcConfig, LoadsFromYamlStrictlyAndPrintsTheEffectiveValues) {
  const auto c = core::loadConfig<EbvcConfig>(
      YAML::Load(
          "{horizon_steps: 30, goal_weight: 10, qp: {backend: alglib_dense_ipm, tolerance: 1e-8}}"),
      "ebvc");
  EXPECT_EQ(c.horizon_steps, 30);
  EXPECT_DOUBLE_EQ(c.goal_weight, 10.0);
  EXPECT_DOUBLE_EQ(c.first_goal_weight, 120.0);
  EXPECT_EQ(c.qp.backend, qp::Backend::kAlglibDenseIpm);
  EXPECT_DOUBLE_EQ(c.qp.tolerance, 1e-8);
  const auto back = core::loadConfig<EbvcConfig>(YAML::Load(core::describeConfig(c, true)));
  EXPECT_EQ(back.horizon_steps, 30);
  EXPECT_EQ(back.qp.backend, qp::Backend::kAlglibDenseIpm);
  try {
    (void)core::loadConfig<EbvcConfig>(YAML::Load("{horizon: 3, qp: {tolerance: 0}}"), "ebvc");
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    ASSERT_EQ(e.violations().size(), 1U) << e.what();
    EXPECT_EQ(e.violations()[0].rfind("ebvc.horizon: unknown key", 0), 0U) << e.violations()[0];
  }
  EXPECT_THROW((void)core::loadConfig<EbvcConfig>(YAML::Load("{qp: {tolerance: 0}}"), "ebvc"),
               core::ConfigError);
}

TEST(EbvcConfig, ConstructorRejectsInvalidConfig) {
  EbvcConfig c;
  c.goal_weight = -1.0;
  EXPECT_THROW(EbvcPlanner(makeTask(0, Vector3(0, 0, 1), Vector3(1, 0, 1), 1), c),
               core::ConfigError);
}

TEST(EbvcConfig, ConstructorRejectsShapeLargerThanWorkspace) {
  RobotTask task = makeTask(0, Vector3(0, 0, 0.5), Vector3(1, 0, 0.5), 1);
  task.workspace = geometry::AlignedBox(Vector3(-1, -1, 0), Vector3(1, 1, 0.1));
  EXPECT_THROW(EbvcPlanner(task, EbvcConfig{}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Dynamics

TEST(IntegratorChain, DoubleIntegratorMatricesAreTheExactDiscretisation) {
  const IntegratorChain chain(2, 0.1);
  EXPECT_DOUBLE_EQ(chain.a()(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(chain.a()(0, 1), 0.1);
  EXPECT_DOUBLE_EQ(chain.a()(1, 0), 0.0);
  EXPECT_DOUBLE_EQ(chain.a()(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(chain.b()(0), 0.005);
  EXPECT_DOUBLE_EQ(chain.b()(1), 0.1);
  EXPECT_EQ(IntegratorChain::forContinuity(2, 0.1).order(), 3);
  EXPECT_THROW(IntegratorChain(0, 0.1), std::invalid_argument);
  EXPECT_THROW(IntegratorChain(2, 0.0), std::invalid_argument);
}

TEST(IntegratorChain, StepCurveIsTheZeroOrderHoldResponse) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const auto random = [&] { return Vector3(u(rng), u(rng), u(rng)); };
  for (int order = 1; order <= 4; ++order) {
    const IntegratorChain chain(order, 0.1);
    std::vector<Vector3> state;
    for (int k = 0; k < order; ++k) {
      state.push_back(random());
    }
    const Vector3 input = random();
    const splines::Bezier curve = chain.stepCurve(state, input);
    const std::vector<Vector3> next = chain.step(state, input);
    ASSERT_EQ(curve.degree(), order);
    for (int k = 0; k < order; ++k) {
      EXPECT_LT((curve.derivative(0.0, k) - state[static_cast<std::size_t>(k)]).norm(), 1e-9)
          << order << " " << k;
      EXPECT_LT((curve.derivative(0.1, k) - next[static_cast<std::size_t>(k)]).norm(), 1e-9)
          << order << " " << k;
    }
    // The held input is the order-th derivative throughout the step.
    for (double t : {0.0, 0.03, 0.1}) {
      EXPECT_LT((curve.derivative(t, order) - input).norm(), 1e-9) << order;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Buffered Voronoi cells

TEST(BufferedVoronoi, HalfSpaceIsTheBisectorMovedByHalfTheRadiusSum) {
  const auto h =
      bufferedVoronoiHalfSpace(Sphere{Vector3(0, 0, 0), 0.1}, Sphere{Vector3(2, 0, 0), 0.4});
  ASSERT_TRUE(h.has_value());
  EXPECT_NEAR(h->signedDistance(Vector3(0.75, 3, -1)), 0.0, 1e-12);
  EXPECT_NEAR(h->signedDistance(Vector3(0, 0, 0)), -0.75, 1e-12);
  EXPECT_NEAR(h->normal().x(), 1.0, 1e-12);
  // The other side's half-space leaves exactly the radius sum between the two.
  const auto back =
      bufferedVoronoiHalfSpace(Sphere{Vector3(2, 0, 0), 0.4}, Sphere{Vector3(0, 0, 0), 0.1});
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->signedDistance(Vector3(1.25, 0, 0)), 0.0, 1e-12);
  const Sphere cube = enclosingSphere(
      geometry::AlignedBox::fromCenterSize(Vector3(1, 2, 3), Vector3::Constant(0.2)));
  EXPECT_NEAR(cube.radius, 0.1732, 1e-4);
  EXPECT_EQ(cube.center, Vector3(1, 2, 3));
  EXPECT_NEAR(surfaceDistance(Sphere{Vector3::Zero(), 0.1}, Sphere{Vector3(1, 0, 0), 0.2}), 0.7,
              1e-12);
}

TEST(BufferedVoronoi, CoincidentSitesHaveNoCell) {
  EXPECT_FALSE(
      bufferedVoronoiHalfSpace(Sphere{Vector3(1, 2, 3), 0.1}, Sphere{Vector3(1, 2, 3), 0.1})
          .has_value());
  EXPECT_FALSE(bufferedVoronoiCell(Vector3(1, 2, 3), Sphere{Vector3::Zero(), 0.1}, {},
                                   {Sphere{Vector3(1, 2, 3), 0.3}})
                   .has_value());
}

TEST(BufferedVoronoi, CellIsStatedOnThePositionWhenTheShapeIsOffset) {
  const Sphere shape{Vector3(0.5, 0, 0), 0.1};
  const auto cell =
      bufferedVoronoiCell(Vector3::Zero(), shape, {Sphere{Vector3(2.5, 0, 0), 0.1}}, {});
  ASSERT_TRUE(cell.has_value());
  ASSERT_EQ(cell->faces.size(), 1U);
  // Sphere centre p + offset may reach the bisector x = 1.5 minus 0.1, i.e. p.x <= 0.9.
  EXPECT_NEAR(cell->faces[0].signedDistance(Vector3(0.9, 0, 0)), 0.0, 1e-12);
  EXPECT_EQ(cell->num_robot_faces, 1);
  EXPECT_EQ(cell->num_obstacle_faces, 0);
  EXPECT_NEAR(cell->maxViolation(Vector3(1.0, 0, 0)), 0.1, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Planning

class EbvcContinuity : public ::testing::TestWithParam<int> {};

TEST_P(EbvcContinuity, FreeSpacePlanStartsAtTheStateAndHeadsToTheGoal) {
  const int c = GetParam();
  EbvcPlanner planner(makeTask(0, Vector3(0, 0, 2), Vector3(8, 0, 2), c), EbvcConfig{});
  Snapshot s = restingAt(Vector3(0, 0, 2), c);
  if (c >= 1) {
    s.state[1] = Vector3(0.5, 0.2, 0.0);
  }
  const PlanResult r = planner.plan(s);
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  EXPECT_EQ(r.trajectory.size(), 50U);
  EXPECT_NEAR(r.trajectory.duration(), 5.0, 1e-9);
  for (const auto& piece : r.trajectory.pieces()) {
    EXPECT_EQ(piece.degree(), c + 1);
  }
  EXPECT_LT(r.trajectory.continuityError(c), 1e-9);
  for (int k = 0; k <= c; ++k) {
    EXPECT_LT((r.trajectory.derivative(0.0, k) - s.state[static_cast<std::size_t>(k)]).norm(),
              1e-12);
  }
  EXPECT_GT(r.trajectory.eval(5.0).x(), 4.0);
  EXPECT_FALSE(r.stages.empty());
}

TEST_P(EbvcContinuity, StateAndInputBoundsHoldAtEveryStep) {
  const int c = GetParam();
  const RobotTask task = makeTask(0, Vector3(-10, -10, 1), Vector3(10, 10, 4), c);
  EbvcPlanner planner(task, EbvcConfig{});
  const PlanResult r = planner.plan(restingAt(Vector3(-10, -10, 1), c));
  ASSERT_TRUE(r.ok()) << r.message;
  const double fraction = EbvcConfig{}.axis_limit_fraction;
  for (int step = 0; step < 50; ++step) {
    const splines::Bezier& piece = r.trajectory.piece(static_cast<std::size_t>(step));
    for (int k = 1; k <= c + 1 && k <= 2; ++k) {
      const double bound = fraction * task.max_derivative[static_cast<std::size_t>(k - 1)] + kTol;
      EXPECT_LE(piece.derivative(0.0, k).cwiseAbs().maxCoeff(), bound) << step << " " << k;
      EXPECT_LE(piece.derivative(piece.duration(), k).cwiseAbs().maxCoeff(), bound)
          << step << " " << k;
    }
  }
  // The box bounds are inscribed in the norm ball: the sampled states obey the norm limits.
  for (int step = 0; step <= 50; ++step) {
    const double t = 0.1 * step;
    EXPECT_LE(r.trajectory.derivative(t, 1).norm(), task.max_derivative[0] + kTol);
    if (c >= 1) {
      EXPECT_LE(r.trajectory.derivative(std::min(t, 4.999), 2).norm(),
                task.max_derivative[1] + kTol);
    }
  }
  // The speed limit is reached on the way: the bound is active, not merely satisfied.
  double fastest = 0.0;
  for (int step = 0; step <= 50; ++step) {
    fastest = std::max(fastest, r.trajectory.derivative(0.1 * step, 1).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(fastest, 0.9 * fraction * task.max_derivative[0]);
}

TEST_P(EbvcContinuity, DynamicsAreConsistentBetweenSteps) {
  const int c = GetParam();
  const RobotTask task = makeTask(0, Vector3(0, 0, 2), Vector3(6, 3, 2), c);
  EbvcPlanner planner(task, EbvcConfig{});
  const PlanResult r = planner.plan(restingAt(Vector3(0, 0, 2), c));
  ASSERT_TRUE(r.ok()) << r.message;
  const IntegratorChain chain = IntegratorChain::forContinuity(c, 0.1);
  std::vector<Vector3> state = stateOf(r.trajectory, 0.0, c);
  for (std::size_t step = 0; step < r.trajectory.size(); ++step) {
    const splines::Bezier& piece = r.trajectory.piece(step);
    const Vector3 input = piece.derivative(0.0, c + 1);
    EXPECT_LT((piece.derivative(0.05, c + 1) - input).norm(), 1e-8)
        << "input is held over the step";
    state = chain.step(state, input);
    for (int k = 0; k <= c; ++k) {
      EXPECT_LT((piece.derivative(piece.duration(), k) - state[static_cast<std::size_t>(k)]).norm(),
                1e-8)
          << step << " " << k;
    }
  }
}

TEST_P(EbvcContinuity, PositionsStayInTheBufferedVoronoiCellAtEveryStep) {
  const int c = GetParam();
  const RobotTask task = makeTask(0, Vector3(0, 0, 2), Vector3(6, 0, 2), c);
  EbvcPlanner planner(task, EbvcConfig{});
  Snapshot s = restingAt(Vector3(0, 0, 2), c);
  const Points others{Vector3(1.0, 0.2, 2.0), Vector3(0.8, -0.9, 2.3), Vector3(-0.5, 1.2, 1.5)};
  for (std::size_t i = 0; i < others.size(); ++i) {
    s.robots.push_back(sensed(static_cast<std::uint32_t>(i + 1), task, others[i]));
  }
  const PlanResult r = planner.plan(s);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto faces = referenceCell(s.state[0], others, robotRadius());
  bool active = false;
  for (int step = 0; step <= 50; ++step) {
    const Vector3 p = r.trajectory.eval(0.1 * step);
    for (const auto& f : faces) {
      EXPECT_LE(f.signedDistance(p), kTol) << "step " << step;
      active = active || f.signedDistance(p) > -1e-3;
    }
  }
  EXPECT_TRUE(active) << "the goal lies beyond the cell, so a face must be reached";
}

INSTANTIATE_TEST_SUITE_P(Ebvc, EbvcContinuity, ::testing::Values(0, 1, 2),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return "C" + std::to_string(param.param);
                         });

TEST(Ebvc, RobotsBeyondTheCheckDistanceDoNotChangeThePlan) {
  const RobotTask task = makeTask(0, Vector3(0, 0, 2), Vector3(6, 0, 2), 1);
  EbvcPlanner planner(task, EbvcConfig{});
  Snapshot alone = restingAt(Vector3(0, 0, 2), 1);
  Snapshot crowd = alone;
  crowd.robots.push_back(
      sensed(1, task, Vector3(2.4, 0, 2)));  // spheres 2.4 - 2 * 0.173 > 2 m apart
  crowd.robots.push_back(sensed(0, task, Vector3(0.1, 0, 2)));  // the ego robot itself
  const PlanResult a = planner.plan(alone);
  const PlanResult b = planner.plan(crowd);
  ASSERT_TRUE(a.ok() && b.ok()) << a.message << " / " << b.message;
  for (int step = 0; step <= 50; ++step) {
    EXPECT_LT((a.trajectory.eval(0.1 * step) - b.trajectory.eval(0.1 * step)).norm(), 1e-9);
  }
  Snapshot near = alone;
  near.robots.push_back(sensed(1, task, Vector3(2.0, 0, 2)));
  const PlanResult n = planner.plan(near);
  ASSERT_TRUE(n.ok()) << n.message;
  EXPECT_LE(n.trajectory.eval(5.0).x(), 1.0 - robotRadius() + kTol);
}

TEST(Ebvc, OverlappingRobotMakesTheProblemInfeasible) {
  const RobotTask task = makeTask(0, Vector3(0, 0, 2), Vector3(6, 0, 2), 1);
  EbvcPlanner planner(task, EbvcConfig{});
  Snapshot s = restingAt(Vector3(0, 0, 2), 1);
  s.robots.push_back(sensed(1, task, Vector3(0.3, 0, 2)));  // closer than 2 r = 0.346 m
  const PlanResult r = planner.plan(s);
  EXPECT_EQ(r.status, PlanStatus::kOptimizationFailed) << r.message;
  EXPECT_TRUE(r.trajectory.empty());
  s.robots[0] = sensed(1, task, Vector3(0, 0, 2));
  EXPECT_EQ(planner.plan(s).status, PlanStatus::kOptimizationFailed);
}

TEST(Ebvc, UnstoppableApproachIsAnOptimizationFailure) {
  const RobotTask task = makeTask(0, Vector3(0, 0, 2), Vector3(6, 0, 2), 1);
  EbvcPlanner planner(task, EbvcConfig{});
  Snapshot s = restingAt(Vector3(0, 0, 2), 1);
  s.state[1] = Vector3(2.0, 0, 0);
  // The cell face is 0.05 m ahead; braking from 2 m/s at 2.8 m/s^2 per axis needs 0.7 m.
  s.robots.push_back(sensed(1, task, Vector3(2 * (0.05 + robotRadius()), 0, 2)));
  const PlanResult r = planner.plan(s);
  EXPECT_EQ(r.status, PlanStatus::kOptimizationFailed) << r.message;
  EXPECT_TRUE(r.trajectory.empty());
}

TEST(Ebvc, CurrentStateBeyondTheBoundsIsAnOptimizationFailure) {
  const RobotTask task = makeTask(0, Vector3(0, 0, 2), Vector3(6, 0, 2), 1);
  EbvcPlanner planner(task, EbvcConfig{});
  Snapshot s = restingAt(Vector3(0, 0, 2), 1);
  s.state[1] = Vector3(3.0, 0, 0);  // above 3.67 / sqrt(3) on x
  const PlanResult r = planner.plan(s);
  EXPECT_EQ(r.status, PlanStatus::kOptimizationFailed);
  EXPECT_NE(r.message.find("derivative 1"), std::string::npos) << r.message;
}

TEST(Ebvc, HonoursTheStopCondition) {
  EbvcPlanner planner(makeTask(0, Vector3(0, 0, 2), Vector3(6, 0, 2), 1), EbvcConfig{});
  const auto flag = std::make_shared<std::atomic<bool>>(true);
  const PlanResult r =
      planner.plan(restingAt(Vector3(0, 0, 2), 1), core::StopCondition::cancelFlag(flag));
  EXPECT_EQ(r.status, PlanStatus::kTimeLimit);
  EXPECT_TRUE(r.trajectory.empty());
}

TEST(Ebvc, RejectsAStateOfTheWrongSize) {
  EbvcPlanner planner(makeTask(0, Vector3(0, 0, 2), Vector3(6, 0, 2), 2), EbvcConfig{});
  EXPECT_EQ(planner.plan(restingAt(Vector3(0, 0, 2), 1)).status, PlanStatus::kInvalidInput);
}

TEST(Ebvc, RepeatedCallsGiveTheSameTrajectory) {
  const RobotTask task = makeTask(0, Vector3(0, 0, 2), Vector3(6, 2, 2), 2);
  EbvcPlanner planner(task, EbvcConfig{});
  Snapshot s = restingAt(Vector3(0, 0, 2), 2);
  s.robots.push_back(sensed(1, task, Vector3(1.0, 0.5, 2.0)));
  const PlanResult a = planner.plan(s);
  const PlanResult b = planner.plan(s);
  ASSERT_TRUE(a.ok() && b.ok());
  for (int step = 0; step <= 50; ++step) {
    EXPECT_EQ(a.trajectory.eval(0.1 * step), b.trajectory.eval(0.1 * step));
  }
}

// ---------------------------------------------------------------------------------------------
// Synchronised multi-robot runs (Sec. 4.6: same snapshot for all, perfect execution for one
// replanning period, previous trajectory kept on failure).

struct RunOutcome {
  bool all_reached{false};
  bool collided{false};
  double min_center_distance{std::numeric_limits<double>::infinity()};
  double duration{0.0};
  int failures{0};
  std::vector<Vector3> final_positions;
};

RunOutcome simulate(const std::vector<RobotTask>& tasks, const EbvcConfig& config,
                    const map::ObstacleMap* obstacles, double max_time) {
  std::vector<std::unique_ptr<EbvcPlanner>> planners;
  std::vector<splines::PiecewiseBezier> trajs;
  std::vector<double> starts;
  for (const auto& task : tasks) {
    planners.push_back(std::make_unique<EbvcPlanner>(task, config));
    const Vector3 p = task.desired.eval(0.0);
    trajs.emplace_back(std::vector<splines::Bezier>{splines::Bezier(Points{p}, 1.0)});
    starts.push_back(0.0);
  }
  RunOutcome run;
  const double period = 0.1;
  const auto position = [&](std::size_t i, double t) { return trajs[i].eval(t - starts[i]); };
  for (double t = 0.0; t < max_time; t += period) {
    std::vector<Snapshot> snaps(tasks.size());
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      snaps[i].time = t;
      snaps[i].state = stateOf(trajs[i], t - starts[i], tasks[i].continuity);
      snaps[i].obstacles = obstacles;
      for (std::size_t j = 0; j < tasks.size(); ++j) {
        if (j != i) {
          snaps[i].robots.push_back(
              {tasks[j].id, tasks[j].shape.translated(position(j, t)), position(j, t)});
        }
      }
    }
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const PlanResult r = planners[i]->plan(snaps[i]);
      if (r.ok()) {
        trajs[i] = r.trajectory;
        starts[i] = t;
      } else {
        ++run.failures;
      }
    }
    for (double dt = 0.0; dt < period - 1e-9; dt += 0.01) {
      for (std::size_t i = 0; i < tasks.size(); ++i) {
        const auto box_i = tasks[i].shape.translated(position(i, t + dt)).inflated(-1e-6);
        for (std::size_t j = i + 1; j < tasks.size(); ++j) {
          run.min_center_distance =
              std::min(run.min_center_distance, (position(i, t + dt) - position(j, t + dt)).norm());
          run.collided =
              run.collided || box_i.intersects(tasks[j].shape.translated(position(j, t + dt)));
        }
        if (obstacles != nullptr) {
          run.collided = run.collided || obstacles->anyIntersecting(box_i);
        }
      }
    }
    run.duration = t + period;
    bool reached = true;
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const Vector3 goal = tasks[i].desired.eval(tasks[i].desired.duration());
      reached = reached && (position(i, t + period) - goal).norm() < 0.25;
    }
    if (reached) {
      run.all_reached = true;
      break;
    }
  }
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    run.final_positions.push_back(position(i, run.duration));
  }
  return run;
}

TEST(EbvcSwap, HeadOnSwapInFreeSpaceCompletesWithoutCollision) {
  for (int c : {1, 2}) {
    // Offset lanes 0.1 m apart: the straight desired paths would collide (0.2 m cubes).
    const std::vector<RobotTask> tasks{makeTask(1, Vector3(-4, 0.05, 2), Vector3(4, 0.05, 2), c),
                                       makeTask(2, Vector3(4, -0.05, 2), Vector3(-4, -0.05, 2), c)};
    const RunOutcome run = simulate(tasks, EbvcConfig{}, nullptr, 30.0);
    EXPECT_TRUE(run.all_reached) << "continuity " << c << " after " << run.duration << " s";
    EXPECT_FALSE(run.collided) << "continuity " << c;
    EXPECT_GE(run.min_center_distance, 2 * robotRadius() - 1e-3) << "continuity " << c;
  }
}

TEST(EbvcSwap, FourRobotCrossingInFreeSpaceCompletesWithoutCollision) {
  std::vector<RobotTask> tasks;
  for (std::uint32_t i = 0; i < 4; ++i) {
    const double angle = 2.0 * std::acos(-1.0) * i / 4.0 + 0.1;
    const Vector3 start(4 * std::cos(angle), 4 * std::sin(angle), 2.0);
    tasks.push_back(makeTask(i, start, Vector3(-start.x(), -start.y(), 2.0), 1));
  }
  const RunOutcome run = simulate(tasks, EbvcConfig{}, nullptr, 40.0);
  EXPECT_TRUE(run.all_reached) << run.duration;
  EXPECT_FALSE(run.collided);
}

TEST(EbvcObstacles, LeafBoxesAreSpheresBufferedLikeRobots) {
  // 0.5 m leaves (Sec. 4.6): enclosing spheres of radius 0.433 m, larger than the robot's.
  map::ObstacleMap obstacles(0.5);
  obstacles.addBox(geometry::AlignedBox(Vector3(1.0, -0.5, 1.5), Vector3(1.5, 0.5, 2.5)));
  ASSERT_EQ(obstacles.size(), 4U);
  const RobotTask task = makeTask(0, Vector3(0, 0, 2), Vector3(6, 0, 2), 1);
  EbvcPlanner planner(task, EbvcConfig{});
  Snapshot s = restingAt(Vector3(0, 0, 2), 1);
  s.obstacles = &obstacles;
  const PlanResult r = planner.plan(s);
  ASSERT_TRUE(r.ok()) << r.message;
  Points sites;
  for (const auto& o : obstacles.boxes()) {
    sites.push_back(o.box.center());
  }
  const auto faces = referenceCell(s.state[0], sites, 0.25 * std::sqrt(3.0));
  double closest = std::numeric_limits<double>::infinity();
  for (int step = 0; step <= 50; ++step) {
    const Vector3 p = r.trajectory.eval(0.1 * step);
    for (const auto& f : faces) {
      EXPECT_LE(f.signedDistance(p), kTol) << "step " << step;
      closest = std::min(closest, -f.signedDistance(p));
    }
    EXPECT_FALSE(obstacles.anyIntersecting(task.shape.translated(p))) << "step " << step;
  }
  EXPECT_LT(closest, 1e-3) << "the obstacle blocks the way to the goal, so a face must be reached";
}

TEST(EbvcObstacles, OnlyObstaclesWithinTheCheckDistanceShapeThePlan) {
  // Sec. 4.6.3.3: o~ limits the obstacles considered at an iteration, so the tail of a 5 s plan
  // may cross obstacles that are still farther than o~; the executed first step is unaffected.
  map::ObstacleMap obstacles(0.5);
  obstacles.addBox(geometry::AlignedBox(Vector3(3.5, -1.5, 0.5), Vector3(4.0, 1.5, 3.5)));
  const RobotTask task = makeTask(0, Vector3(0, 0, 2), Vector3(6, 0, 2), 2);
  Snapshot s = restingAt(Vector3(0, 0, 2), 2);
  s.obstacles = &obstacles;
  const auto hits = [&](const splines::PiecewiseBezier& traj, double until) {
    for (double t = 0.0; t <= until; t += 0.01) {
      if (obstacles.anyIntersecting(task.shape.translated(traj.eval(t)))) {
        return true;
      }
    }
    return false;
  };
  EbvcPlanner near_sighted(task, EbvcConfig{});
  const PlanResult a = near_sighted.plan(s);
  ASSERT_TRUE(a.ok()) << a.message;
  EXPECT_FALSE(hits(a.trajectory, 0.1));
  EXPECT_TRUE(hits(a.trajectory, a.trajectory.duration()));
  EbvcConfig far{};
  far.obstacle_check_distance = 10.0;
  EbvcPlanner far_sighted(task, far);
  const PlanResult b = far_sighted.plan(s);
  ASSERT_TRUE(b.ok()) << b.message;
  EXPECT_FALSE(hits(b.trajectory, b.trajectory.duration()));
}

TEST(EbvcObstacles, WallAcrossTheDesiredPathDeadlocksTheRobot) {
  // Sec. 4.6.3.3 (Table 4.3, exp. 9): with straight desired trajectories through obstacles,
  // eBVC robots stop in front of them; nothing in the formulation leads around the wall.
  map::ObstacleMap obstacles(0.5);
  obstacles.addBox(geometry::AlignedBox(Vector3(2.0, -1.5, 1.0), Vector3(2.5, 1.5, 3.0)));
  const std::vector<RobotTask> tasks{makeTask(0, Vector3(0, 0, 2), Vector3(5, 0, 2), 1)};
  const RunOutcome run = simulate(tasks, EbvcConfig{}, &obstacles, 5.0);
  EXPECT_FALSE(run.all_reached);
  EXPECT_FALSE(run.collided);
  EXPECT_EQ(run.failures, 0);
  EXPECT_LT(run.final_positions[0].x(), 2.0 - 0.1);
  EXPECT_GT(run.final_positions[0].x(), 1.5);
}

}  // namespace
}  // namespace mrnav::planning::bvc
