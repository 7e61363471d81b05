/// The planner conformance suite (conventions "Tests", after OMPL's PlannerTest): every planner
/// of the registry (planning/registry.hpp) passes it with its default config. A planner whose
/// entry declares a finite obstacle_guarantee_s must keep only that prefix of a plan out of
/// obstacles (e.g. eBVC); by default the whole plan must be collision-free. A planner whose entry
/// says it does not avoid static obstacles (BVC, AsyncBVC: Ch. 5 is obstacle-free) skips the
/// obstacle tests and gets no obstacles in the others. Teammates are given both ways, as sensed
/// robots and as the teammate constraints a DSHT would hand out, so every planner sees them in
/// the form it reads. Work limits given in wall-clock time are replaced by machine-independent
/// ones (DREAM's T_search by an expansion budget, machineIndependent() below), so that a verdict,
/// determinism in particular, does not depend on how loaded the machine running the tests is.

#include "planner_conformance.hpp"

#include "planning/registry.hpp"

namespace mrnav::planning::testing {
namespace {

/// The planner section of the suite: empty (the defaults) except for planners whose search
/// stops at a wall-clock limit, which get an expansion budget and a limit that never binds.
YAML::Node machineIndependent(const std::string& planner) {
  if (planner == "dream") {
    return YAML::Load("{search_time_limit: 1000.0, max_expansions: 5000}");
  }
  return YAML::Node();
}

class PlannerConformance : public ::testing::TestWithParam<std::string> {
 protected:
  [[nodiscard]] const PlannerEntry& entry() const { return plannerEntry(GetParam()); }
  [[nodiscard]] std::unique_ptr<Planner> make(RobotTask task) const {
    return entry()
        .load(machineIndependent(GetParam()), "planner." + GetParam(), PlannerContext{})
        ->create(std::move(task));
  }
  /// End of the part of a plan of length `duration` that must be collision-free.
  [[nodiscard]] double safeUntil(double duration) const {
    return std::min(duration, entry().obstacle_guarantee_s);
  }
  /// `map` for planners that avoid static obstacles, none for the others.
  [[nodiscard]] const map::ObstacleMap* obstaclesFor(const map::ObstacleMap& map) const {
    return entry().avoids_static_obstacles ? &map : nullptr;
  }
};

#define MRNAV_SKIP_WITHOUT_OBSTACLE_AVOIDANCE()                                          \
  if (!this->entry().avoids_static_obstacles) {                                          \
    GTEST_SKIP() << GetParam() << " does not avoid static obstacles (registry entry)"; \
  }


TEST_P(PlannerConformance, TrivialProblemSucceedsAndMovesTowardGoal) {
  const Vector3 start(0, 0, 1.5);
  const Vector3 goal(6, 0, 1.5);
  auto planner = this->make(makeTask(start, goal));
  const PlanResult r = planner->plan(atRest(start, 2));
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  ASSERT_FALSE(r.trajectory.empty());
  const double t = std::min(1.0, r.trajectory.duration());
  EXPECT_LT((r.trajectory.eval(t) - goal).norm(), (start - goal).norm() - 0.1);
  EXPECT_LT((r.trajectory.eval(r.trajectory.duration()) - goal).norm(), (start - goal).norm());
  EXPECT_GT(r.total_seconds, 0.0);
}

TEST_P(PlannerConformance, BlockedGoalReturnsAStatusAndStaysSafe) {
  MRNAV_SKIP_WITHOUT_OBSTACLE_AVOIDANCE();
  // The goal sits inside a closed shell of obstacle boxes.
  const Vector3 start(0, 0, 2.0);
  const Vector3 goal(5, 0, 2.0);
  map::ObstacleMap map(0.5);
  const geometry::AlignedBox outer =
      geometry::AlignedBox::fromCenterSize(goal, Vector3::Constant(3.0));
  const geometry::AlignedBox inner =
      geometry::AlignedBox::fromCenterSize(goal, Vector3::Constant(2.0));
  for (double x = outer.min().x(); x < outer.max().x(); x += 0.5) {
    for (double y = outer.min().y(); y < outer.max().y(); y += 0.5) {
      for (double z = outer.min().z(); z < outer.max().z(); z += 0.5) {
        const Vector3 c(x + 0.25, y + 0.25, z + 0.25);
        if (!inner.contains(c)) {
          map.addBox(geometry::AlignedBox(Vector3(x, y, z), Vector3(x + 0.5, y + 0.5, z + 0.5)));
        }
      }
    }
  }
  RobotTask task = makeTask(start, goal);
  auto planner = this->make(task);
  Snapshot s = atRest(start, 2);
  s.obstacles = &map;
  // The claim: every call either reports a planning status (never kInvalidInput) or returns a
  // plan that stays out of the shell, most calls do return such a plan (the goal is unreachable,
  // the approach is not), and the robot ends up closer to the goal without entering the shell.
  int successes = 0;
  for (int iteration = 0; iteration < 10; ++iteration) {
    const PlanResult r = planner->plan(s);
    if (!r.ok()) {
      EXPECT_NE(r.status, PlanStatus::kInvalidInput) << r.message;
      continue;
    }
    ++successes;
    EXPECT_TRUE(std::isnan(firstObstacleHit(r.trajectory, task.shape, map, 0.0,
                                            this->safeUntil(r.trajectory.duration()))));
    s.state = stateAt(r.trajectory, 0.1, 2);
    s.time += 0.1;
  }
  EXPECT_GE(successes, 5) << "a blocked goal must not stop the planner from approaching it";
  EXPECT_LT((s.state[0] - goal).norm(), (start - goal).norm() - 0.2);
  EXPECT_FALSE(map.anyIntersecting(task.shape.translated(s.state[0])));
}

TEST_P(PlannerConformance, RejectsInvalidSnapshots) {
  auto planner = this->make(makeTask(Vector3(0, 0, 1), Vector3(3, 0, 1)));
  Snapshot wrong_size = atRest(Vector3(0, 0, 1), 1);
  EXPECT_EQ(planner->plan(wrong_size).status, PlanStatus::kInvalidInput);
  Snapshot empty;
  EXPECT_EQ(planner->plan(empty).status, PlanStatus::kInvalidInput);
  Snapshot nan_state = atRest(Vector3(0, 0, 1), 2);
  nan_state.state[1].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(planner->plan(nan_state).status, PlanStatus::kInvalidInput);
  Snapshot inf_position = atRest(Vector3(0, 0, 1), 2);
  inf_position.state[0].x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(planner->plan(inf_position).status, PlanStatus::kInvalidInput);
  Snapshot bad_obstacle = atRest(Vector3(0, 0, 1), 2);
  DynamicObstacle obstacle;
  obstacle.velocity.z() = std::numeric_limits<double>::infinity();
  bad_obstacle.dynamic_obstacles.push_back(obstacle);
  EXPECT_EQ(planner->plan(bad_obstacle).status, PlanStatus::kInvalidInput);
  Snapshot modelless = atRest(Vector3(0, 0, 1), 2);
  modelless.dynamic_obstacles.emplace_back();
  modelless.dynamic_obstacles.back().behaviors.push_back(BehaviorHypothesis{});
  EXPECT_EQ(planner->plan(modelless).status, PlanStatus::kInvalidInput);
}

TEST_P(PlannerConformance, MatchesStartStateUpToContinuity) {
  for (int c : {1, 2}) {
    const Vector3 start(0, 0, 2);
    auto planner = this->make(makeTask(start, Vector3(6, 2, 2), c));
    Snapshot s = atRest(start, c);
    s.state[1] = Vector3(1.0, 0.5, -0.2);
    if (c >= 2) {
      s.state[2] = Vector3(0.3, -0.2, 0.1);
    }
    const PlanResult r = planner->plan(s);
    ASSERT_TRUE(r.ok()) << "c=" << c << " " << toString(r.status) << ": " << r.message;
    for (int k = 0; k <= c; ++k) {
      EXPECT_LT((r.trajectory.derivative(0.0, k) - s.state[static_cast<std::size_t>(k)]).norm(),
                1e-6)
          << "c=" << c << " k=" << k;
    }
  }
}

TEST_P(PlannerConformance, TrajectoryIsContinuousUpToDegree) {
  map::ObstacleMap map(0.5);
  map.addBox(geometry::AlignedBox(Vector3(2.0, -0.5, 0.0), Vector3(2.5, 0.5, 5.0)));
  for (int c : {1, 2}) {
    const Vector3 start(0, 0, 2);
    auto planner = this->make(makeTask(start, Vector3(6, 0, 2), c));
    Snapshot s = atRest(start, c);
    s.obstacles = this->obstaclesFor(map);
    s.state[1] = Vector3(0.5, 0.0, 0.0);
    const PlanResult r = planner->plan(s);
    ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
    EXPECT_LT(r.trajectory.continuityError(c), 1e-6) << "c=" << c;
  }
}

TEST_P(PlannerConformance, AvoidsObstacles) {
  MRNAV_SKIP_WITHOUT_OBSTACLE_AVOIDANCE();
  map::ObstacleMap map(0.5);
  for (const Vector3& c : {Vector3(2.0, 0.0, 0.0), Vector3(3.5, 1.0, 0.0), Vector3(3.5, -1.0, 0.0),
                           Vector3(5.0, 0.0, 0.0)}) {
    map.addBox(geometry::AlignedBox(c + Vector3(-0.5, -0.5, 0.0), c + Vector3(0.5, 0.5, 5.0)));
  }
  const Vector3 start(0, 0, 2);
  RobotTask task = makeTask(start, Vector3(7, 0, 2));
  auto planner = this->make(task);
  Snapshot s = atRest(start, 2);
  s.state[1] = Vector3(1.0, 0.0, 0.0);
  s.obstacles = &map;
  for (int iteration = 0; iteration < 5; ++iteration) {
    const PlanResult r = planner->plan(s);
    ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
    EXPECT_TRUE(std::isnan(firstObstacleHit(r.trajectory, task.shape, map, 0.0,
                                            this->safeUntil(r.trajectory.duration()))));
    s.state = stateAt(r.trajectory, 0.1, 2);
    s.time += 0.1;
  }
}

TEST_P(PlannerConformance, AvoidsOtherRobots) {
  const Vector3 start(0, 0, 2);
  RobotTask task = makeTask(start, Vector3(7, 0, 2));
  auto planner = this->make(task);
  Snapshot s = atRest(start, 2);
  s.state[1] = Vector3(1.0, 0.0, 0.0);
  // A robot beside the path, 0.2 m away; head-on at speed it would ask for a stop no planner
  // can make within one replanning period.
  SensedRobot other;
  other.id = RobotId{7};
  other.position = Vector3(0.6, 0.4, 2.0);
  other.shape = geometry::AlignedBox::fromCenterSize(other.position, Vector3::Constant(0.2));
  s.robots.push_back(other);
  for (int iteration = 0; iteration < 5; ++iteration) {
    // The same robot as the DSHT constraint of a teammate whose success signals arrive at
    // once: the bisector of the two current centres (it separates the equal cubes), ego on its
    // negative side.
    s.teammate_constraints.assign(
        1, TeammateConstraint{other.id, geometry::Hyperplane::throughPoint(
                                            other.position - s.state[0],
                                            0.5 * (other.position + s.state[0]))});
    const PlanResult r = planner->plan(s);
    ASSERT_TRUE(r.ok()) << "iteration " << iteration << ": " << toString(r.status) << ": " << r.message;
    for (double t = 0.0; t <= kRobotSafeHorizon; t += kCheckStep) {
      ASSERT_FALSE(task.shape.translated(r.trajectory.eval(t)).intersects(other.shape))
          << "t=" << t;
    }
    s.state = stateAt(r.trajectory, 0.1, 2);
    s.time += 0.1;
  }
}

TEST_P(PlannerConformance, ObeysDynamicLimits) {
  const Vector3 start(-5, -5, 1);
  RobotTask task = makeTask(start, Vector3(8, 6, 3));
  auto planner = this->make(task);
  Snapshot s = atRest(start, 2);
  s.state[1] = Vector3(2.0, 1.0, 0.0);
  for (int iteration = 0; iteration < 10; ++iteration) {
    const PlanResult r = planner->plan(s);
    ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
    EXPECT_LE(worstLimitRatio(r.trajectory, task.max_derivative), 1.0 + 1e-6);
    s.state = stateAt(r.trajectory, 0.1, 2);
    s.time += 0.1;
  }
}

TEST_P(PlannerConformance, HonoursStopCondition) {
  const Vector3 start(0, 0, 1);
  auto planner = this->make(makeTask(start, Vector3(10, 0, 1)));
  const PlanResult expired =
      planner->plan(atRest(start, 2), core::StopCondition::after(std::chrono::nanoseconds(0)));
  EXPECT_EQ(expired.status, PlanStatus::kTimeLimit) << expired.message;
  EXPECT_LT(expired.total_seconds, 0.5);
  auto flag = std::make_shared<std::atomic<bool>>(true);
  const PlanResult cancelled =
      planner->plan(atRest(start, 2), core::StopCondition::cancelFlag(flag));
  EXPECT_EQ(cancelled.status, PlanStatus::kTimeLimit) << cancelled.message;
  const PlanResult afterwards = planner->plan(atRest(start, 2));
  EXPECT_TRUE(afterwards.ok()) << afterwards.message;
}

TEST_P(PlannerConformance, RepeatedCallsAreSafeAndDeterministic) {
  map::ObstacleMap map(0.5);
  map.addBox(geometry::AlignedBox(Vector3(3.0, -1.0, 0.0), Vector3(4.0, 0.5, 5.0)));
  const Vector3 start(0, 0, 2);
  const Vector3 goal(8, 0, 2);
  RobotTask task = makeTask(start, goal);
  auto planner = this->make(task);
  Snapshot s = atRest(start, 2);
  s.obstacles = this->obstaclesFor(map);
  const PlanResult a = planner->plan(s);
  const PlanResult b = planner->plan(s);
  ASSERT_TRUE(a.ok() && b.ok()) << a.message << " / " << b.message;
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_EQ(a.trajectory.piece(i).controlPoints(), b.trajectory.piece(i).controlPoints());
    EXPECT_EQ(a.trajectory.piece(i).duration(), b.trajectory.piece(i).duration());
  }
  double closest = (start - goal).norm();
  for (int iteration = 0; iteration < 40; ++iteration) {
    const PlanResult r = planner->plan(s);
    ASSERT_TRUE(r.ok()) << "iteration " << iteration << ": " << toString(r.status) << ": "
                        << r.message;
    if (s.obstacles != nullptr) {
      EXPECT_TRUE(std::isnan(firstObstacleHit(r.trajectory, task.shape, map, 0.0, 0.1)));
    }
    s.state = stateAt(r.trajectory, 0.1, 2);
    s.time += 0.1;
    closest = std::min(closest, (s.state[0] - goal).norm());
  }
  EXPECT_LT(closest, (start - goal).norm() - 2.0);
}


INSTANTIATE_TEST_SUITE_P(Registry, PlannerConformance, ::testing::ValuesIn(plannerNames()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) { return param_info.param; });

}  // namespace
}  // namespace mrnav::planning::testing
