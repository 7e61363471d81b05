/// DREAM's trajectory optimisation (Sec. 6.3.4, App. B) and the planner end to end (Sec. 6.3).

#include "planner_conformance.hpp"
#include "dream_test_support.hpp"

#include "collision/separating_hyperplane.hpp"
#include "planning/dream/dream_planner.hpp"
#include "planning/dream/sweep_collision.hpp"
#include "planning/registry.hpp"
#include "prediction/behavior_models.hpp"

#include <gtest/gtest.h>

namespace mrnav::planning::dream {
namespace {

using geometry::AlignedBox;
using testing::atRest;
using testing::makeTask;
using testing::stateAt;

/// Largest violation of the per-axis limits gamma_k / sqrt(3) over the derivative control
/// points of every piece.
double worstAxisLimit(const splines::PiecewiseBezier& f, const std::vector<double>& limits) {
  double worst = -1e9;
  for (const splines::Bezier& piece : f.pieces()) {
    for (std::size_t k = 1; k <= limits.size(); ++k) {
      const splines::Bezier d = piece.derivativeCurve(static_cast<int>(k));
      for (std::size_t i = 0; i < d.controlPoints().size(); ++i) {
        worst = std::max(worst, d.controlPoints()[i].cwiseAbs().maxCoeff() -
                                    limits[k - 1] / std::sqrt(3.0));
      }
    }
  }
  return worst;
}

using test_support::movingObstacle;

DreamConfig deterministicConfig() {
  DreamConfig c;
  c.search_time_limit = 10.0;
  c.max_expansions = 5000;
  return c;
}

TEST(DreamConfig, DefaultsAreTheDissertationsAndValidate) {
  const DreamConfig c;
  EXPECT_EQ(c.existence_threshold, 0.1);
  EXPECT_EQ(c.search_max_speed, 5.0);
  EXPECT_EQ(c.min_search_horizon, 2.0);
  EXPECT_EQ(c.horizon_multiplier, 1.5);
  EXPECT_EQ(c.bezier_degree, 13);
  EXPECT_EQ(c.forward_speeds, (std::vector<double>{2.0, 3.5, 4.5}));
  EXPECT_EQ(c.forward_durations, (std::vector<double>{0.5, 0.5, 0.5}));
  EXPECT_EQ(c.energy_weights, (std::vector<double>{2.8, 4.2, 0.0, 0.2}));
  EXPECT_EQ(c.position_weights, (std::vector<double>{10, 20, 30, 40}));
  EXPECT_EQ(c.velocity_weights, (std::vector<double>{10, 20, 30, 40}));
  EXPECT_EQ(c.search_time_limit, 0.075);
  EXPECT_EQ(c.teammate_horizon, 1.0);
  EXPECT_EQ(c.desired_horizon, 2.5);
  EXPECT_NO_THROW(core::validateConfig(c, "dream"));
  DreamConfig bad;
  bad.forward_durations = {0.5};
  bad.horizon_multiplier = 0.5;
  bad.forward_speeds = {2.0, 3.5, 6.0};
  try {
    core::validateConfig(bad, "dream");
    FAIL() << "expected a ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.violations().size(), 3U);
  }
}

/// The 8 m crossing of the column-field tests below: 6 m/s and 8 m/s^2 limits.
RobotTask columnCrossingTask(const Vector3& start) {
  RobotTask task = makeTask(start, start + Vector3(8, 0, 0));
  task.max_derivative = {6.0, 8.0};
  return task;
}

/// A search budget that finds the optimal path through the column fields below.
DreamConfig columnCrossingConfig() {
  DreamConfig config = deterministicConfig();
  config.max_expansions = 40000;
  return config;
}

TEST(DreamTrajectory, MeetsContinuityLimitsAndObstacleConstraints) {
  // A forest-like field of columns between start and goal, the robot moving at the start.
  map::ObstacleMap map(0.5);
  for (const Vector3& c : {Vector3(2.0, 0.0, 0.0), Vector3(3.5, 1.0, 0.0), Vector3(3.5, -1.0, 0.0),
                           Vector3(5.0, 0.0, 0.0), Vector3(5.0, 2.0, 0.0)}) {
    map.addBox(AlignedBox(c + Vector3(-0.5, -0.5, 0.0), c + Vector3(0.5, 0.5, 5.0)));
  }
  const Vector3 start(0, 0, 2);
  const RobotTask task = columnCrossingTask(start);
  DreamPlanner planner(task, columnCrossingConfig());
  Snapshot s = atRest(start, 2);
  s.state[1] = Vector3(1.5, 0.5, 0.0);
  s.state[2] = Vector3(0.5, 0.0, 0.0);
  s.obstacles = &map;
  const PlanResult r = planner.plan(s);
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  const DreamDiagnostics& d = planner.lastDiagnostics();
  EXPECT_EQ(d.search_status, SearchStatus::kOptimal);
  EXPECT_EQ(d.path.back().static_probability, 0.0);
  ASSERT_EQ(r.trajectory.size() + 1, d.path.size()) << "one Bezier piece per segment";
  for (std::size_t l = 0; l < r.trajectory.size(); ++l) {
    EXPECT_EQ(r.trajectory.piece(l).degree(), 13);
    EXPECT_NEAR(r.trajectory.piece(l).duration(), d.path[l + 1].t - d.path[l].t, 1e-12);
  }
  for (int k = 0; k <= 2; ++k) {
    EXPECT_LT((r.trajectory.derivative(0.0, k) - s.state[static_cast<std::size_t>(k)]).norm(), 1e-9);
  }
  EXPECT_LT(r.trajectory.continuityError(2), 1e-9);
  EXPECT_LE(worstAxisLimit(r.trajectory, task.max_derivative), 1e-6);
  EXPECT_LE(testing::worstLimitRatio(r.trajectory, task.max_derivative), 1.0 + 1e-6);
  EXPECT_TRUE(std::isnan(testing::firstObstacleHit(r.trajectory, task.shape, map, 0.0,
                                                   r.trajectory.duration())));
  // App. B: far fewer planes than obstacle boxes times pieces.
  const int boxes = static_cast<int>(map.size());
  EXPECT_GT(d.static_planes, 0);
  EXPECT_LT(d.static_planes, boxes * static_cast<int>(r.trajectory.size()));
  EXPECT_GT(d.skipped_regions, 0);
}

TEST(DreamTrajectory, EveryAvoidedRegionIsEitherSkippedOrSeparated) {
  // Many more boxes than the 32 regions App. B handles before filtering the rest: columns on the
  // way and a far row of boxes. Each (piece, box) region is either separated (a plane) or
  // skipped, so the counts add up to boxes x pieces (no obstacle is hit: O is empty).
  map::ObstacleMap map(0.5);
  for (const Vector3& c : {Vector3(2.0, 0.0, 0.0), Vector3(3.5, 1.0, 0.0), Vector3(3.5, -1.0, 0.0),
                           Vector3(5.0, 0.0, 0.0)}) {
    map.addBox(AlignedBox(c + Vector3(-0.5, -0.5, 0.0), c + Vector3(0.5, 0.5, 5.0)));
  }
  for (int i = 0; i < 40; ++i) {
    const Vector3 c(-4.0 + 0.5 * i, 6.0 + 0.25 * (i % 3), 1.0);
    map.addBox(AlignedBox(c, c + Vector3(0.5, 0.5, 0.5)));
  }
  const Vector3 start(0, 0, 2);
  const RobotTask task = columnCrossingTask(start);
  DreamPlanner planner(task, columnCrossingConfig());
  Snapshot s = atRest(start, 2);
  s.obstacles = &map;
  const PlanResult r = planner.plan(s);
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  const DreamDiagnostics& d = planner.lastDiagnostics();
  ASSERT_EQ(d.path.back().static_probability, 0.0);
  const int regions = static_cast<int>(map.size()) * static_cast<int>(r.trajectory.size());
  ASSERT_GT(static_cast<int>(map.size()), 32);
  EXPECT_EQ(d.static_planes + d.skipped_regions, regions);
  EXPECT_GT(d.skipped_regions, 0);
  EXPECT_TRUE(std::isnan(testing::firstObstacleHit(r.trajectory, task.shape, map, 0.0,
                                                   r.trajectory.duration())));
}

TEST(DreamPlanner, AvoidsAMovingObstacleOverTime) {
  // An obstacle crossing the robot's line; the robot replans every 0.1 s while the obstacle
  // moves as predicted, and keeps executing its previous plan when a call fails (Sec. 6.3).
  const Vector3 start(0, 0, 2);
  RobotTask task = makeTask(start, Vector3(10, 0, 2));
  task.max_derivative = {6.0, 8.0};
  DreamPlanner planner(task, deterministicConfig());
  Snapshot s = atRest(start, 2);
  DynamicObstacle obstacle = movingObstacle(Vector3(5, -5, 2), Vector3(0, 1.5, 0));
  splines::PiecewiseBezier executing;
  double executed = 0.0;  // time spent on `executing`
  int successes = 0;
  int with_dynamic_planes = 0;
  for (int iteration = 0; iteration < 40; ++iteration) {
    s.dynamic_obstacles = {obstacle};
    const PlanResult r = planner.plan(s);
    if (r.ok()) {
      ++successes;
      with_dynamic_planes += planner.lastDiagnostics().dynamic_planes > 0 ? 1 : 0;
      // A plan whose discrete path avoids the model keeps clear of the predicted motion.
      const double horizon =
          planner.lastDiagnostics().path.back().dynamic_probability == 0.0 ? 1.0 : 0.0;
      for (double t = 0.0; t <= std::min(horizon, r.trajectory.duration()); t += 0.01) {
        const AlignedBox robot = task.shape.translated(r.trajectory.eval(t));
        EXPECT_FALSE(robot.intersects(obstacle.shape.translated(obstacle.position +
                                                                obstacle.velocity * t)))
            << "iteration " << iteration << " t=" << t;
      }
      executing = r.trajectory;
      executed = 0.0;
    }
    ASSERT_FALSE(executing.empty()) << "the first call must succeed";
    executed += 0.1;
    s.state = stateAt(executing, executed, 2);
    s.time += 0.1;
    obstacle.position += obstacle.velocity * 0.1;
    ASSERT_FALSE(task.shape.translated(s.state[0]).intersects(obstacle.shape.translated(obstacle.position)))
        << "iteration " << iteration;
  }
  // Grazing the conservative sweeps sometimes leaves the QP no room (Sec. 6.3.4: no
  // feasibility proof for continuity and limits); most calls succeed.
  EXPECT_GE(successes, 24);
  EXPECT_GT(with_dynamic_planes, 0) << "the behaviour model's sweeps constrain the QP";
  EXPECT_GT(s.state[0].x(), 5.0) << "the robot got past the obstacle's lane";
}

TEST(DreamPlanner, RespectsADshtPlaneUntilTTeam) {
  // Teammate plane y <= 0.5 - 0.1 for the shape; the desired line runs at y = 2, beyond it.
  const Vector3 start(0, 0, 2);
  RobotTask task = makeTask(start, Vector3(8, 2, 2));
  task.max_derivative = {6.0, 8.0};
  DreamPlanner planner(task, deterministicConfig());
  Snapshot s = atRest(start, 2);
  s.teammate_constraints = {
      TeammateConstraint{RobotId{3}, geometry::Hyperplane(Vector3::UnitY(), -0.5)}};
  const PlanResult r = planner.plan(s);
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  EXPECT_GT(planner.lastDiagnostics().teammate_planes, 0);
  // Every piece that starts before T_team keeps the shape on the ego side.
  const DreamDiagnostics& d = planner.lastDiagnostics();
  double piece_start = 0.0;
  for (std::size_t l = 0; l < r.trajectory.size(); ++l) {
    if (d.path[l].t < 1.0) {
      for (const Vector3& p : r.trajectory.piece(l).controlPoints()) {
        EXPECT_LE(p.y() + 0.1, 0.5 + 1e-6) << "piece " << l;
      }
    }
    piece_start += r.trajectory.piece(l).duration();
  }
  EXPECT_GT(piece_start, 1.0);
}

/// A DSHT active set as DREAM sees it with delays: one binding plane y <= 0.5 (for the shape),
/// copies of it, slightly looser tilted versions, and planes of far teammates.
std::vector<TeammateConstraint> crowdedActiveSet() {
  std::vector<TeammateConstraint> set;
  for (int k = 0; k < 8; ++k) {
    set.push_back({RobotId{3}, geometry::Hyperplane(Vector3::UnitY(), -0.5)});
    set.push_back({RobotId{3}, geometry::Hyperplane(Vector3(0.02 * k, 1.0, 0.0).normalized(),
                                                    -0.6 - 0.1 * k)});
    set.push_back({RobotId{static_cast<std::uint32_t>(4 + k)},
                   geometry::Hyperplane(-Vector3::UnitY(), -30.0 - k)});
  }
  return set;
}

/// A robot at rest at (0, 0, 2) heading for (8, 2, 2) beyond the planes of crowdedActiveSet().
struct CrowdedCase {
  RobotTask task{makeTask(Vector3(0, 0, 2), Vector3(8, 2, 2))};
  Snapshot s{atRest(Vector3(0, 0, 2), 2)};
  CrowdedCase() {
    task.max_derivative = {6.0, 8.0};
    s.teammate_constraints = crowdedActiveSet();
  }
};

TEST(DreamPlanner, TeammatePlanePruningDropsOnlyPlanesThatCannotBind) {
  const CrowdedCase crowded;
  const RobotTask& task = crowded.task;
  const Snapshot& s = crowded.s;
  DreamConfig off = deterministicConfig();
  off.prune_teammate_planes = false;
  DreamPlanner pruning(task, deterministicConfig());
  DreamPlanner full(task, off);
  const PlanResult a = pruning.plan(s);
  const PlanResult b = full.plan(s);
  ASSERT_TRUE(a.ok()) << toString(a.status) << ": " << a.message;
  ASSERT_TRUE(b.ok()) << toString(b.status) << ": " << b.message;
  const DreamDiagnostics& d = pruning.lastDiagnostics();
  EXPECT_EQ(full.lastDiagnostics().pruned_teammate_planes, 0);
  EXPECT_EQ(d.teammate_planes, full.lastDiagnostics().teammate_planes);
  // Per piece before T_team, at most the binding plane and the tilted ones that cut the box stay.
  EXPECT_GT(d.pruned_teammate_planes, d.teammate_planes / 2);
  EXPECT_LT(d.qp_rows, full.lastDiagnostics().qp_rows);
  // Both plans keep the shape on the ego side of every plane, pruned ones included, before
  // T_team, and make the same decision.
  for (const PlanResult* r : {&a, &b}) {
    const DreamDiagnostics& dd = r == &a ? d : full.lastDiagnostics();
    for (std::size_t l = 0; l < r->trajectory.size(); ++l) {
      if (dd.path[l].t >= 1.0) {
        continue;
      }
      for (const TeammateConstraint& c : s.teammate_constraints) {
        const geometry::Hyperplane shifted = collision::shiftByShape(c.plane, task.shape);
        for (const Vector3& p : r->trajectory.piece(l).controlPoints()) {
          EXPECT_LE(shifted.signedDistance(p), 1e-6) << "piece " << l;
        }
      }
    }
  }
  EXPECT_LT((a.trajectory.eval(a.trajectory.duration()) - b.trajectory.eval(b.trajectory.duration()))
                .norm(),
            1e-3);
}

TEST(DreamTrajectory, PrunedPiecesAreBoxedAndVerifiedAgainstEveryPlane) {
  const CrowdedCase crowded;
  const RobotTask& task = crowded.task;
  const Snapshot& s = crowded.s;
  DreamPlanner planner(task, deterministicConfig());
  ASSERT_TRUE(planner.plan(s).ok());
  const DreamConfig config = deterministicConfig();
  TrajectoryOptimizer optimizer(config, task.continuity);
  OptimizationInput in;
  const DreamSearch search;  // models are unused without dynamic obstacles
  const std::vector<DynamicObstacle> none;
  in.path = &planner.lastDiagnostics().path;
  in.models = &search.models();
  in.dynamic = &none;
  in.teammates = &s.teammate_constraints;
  in.state = s.state;
  in.shape = task.shape;
  in.positions = AlignedBox(Vector3(-25, -25, 0), Vector3(25, 25, 6));
  in.max_derivative = task.max_derivative;
  const OptimizationResult r = optimizer.optimize(in, core::StopCondition{});
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_GT(r.pruned_teammate_planes, 0);
  for (std::size_t l = 0; l < r.pruned.size(); ++l) {
    if (r.pruned[l].empty()) {
      EXPECT_EQ(r.piece_bounds[l].min(), in.positions.min());
      continue;
    }
    // The box is the segment's grown by gamma_1 / sqrt(3) times its duration, within the
    // workspace.
    const PathState& from = (*in.path)[l];
    const PathState& to = (*in.path)[l + 1];
    const AlignedBox reach =
        AlignedBox::around(Points{from.p, to.p}).inflated(6.0 / std::sqrt(3.0) * (to.t - from.t));
    EXPECT_LT((r.piece_bounds[l].min() - reach.min().cwiseMax(in.positions.min())).norm(), 1e-12);
    EXPECT_LT((r.piece_bounds[l].max() - reach.max().cwiseMin(in.positions.max())).norm(), 1e-12);
    for (const Vector3& p : r.trajectory.piece(l).controlPoints()) {
      for (const PieceConstraint& c : r.pruned[l]) {
        EXPECT_LE(c.plane.signedDistance(p), 1e-6);
      }
    }
  }
  EXPECT_FALSE(r.widened);
}

// A plan whose last piece (REACHGOAL up to tau') lasts 0.04 s, in workspace coordinates ~20 m from
// the origin, as on Table 6.16's circle: the snap term makes that piece's energy Hessian ~1e16.
// The sparse IPM solves it without the dense fallback, and the control points meet every
// constraint in world units.
TEST(DreamTrajectory, ShortLastPieceFarFromTheOriginSolvesInTheSparseIpm) {
  const Vector3 start(18.0, -12.0, 2.0);
  const Vector3 velocity(3.0, 0.0, 0.0);
  map::ObstacleMap map(0.5);
  for (const Vector3& c : {Vector3(19.5, -11.0, 0.0), Vector3(21.5, -13.0, 0.0), Vector3(23.5, -11.0, 0.0)}) {
    map.addBox(AlignedBox(c + Vector3(-0.5, -0.5, 0.0), c + Vector3(0.5, 0.5, 5.0)));
  }
  std::vector<PathState> path(6);
  for (std::size_t l = 0; l < path.size(); ++l) {
    path[l].t = 0.5 * static_cast<double>(std::min<std::size_t>(l, 4));
    path[l].p = start + velocity * path[l].t;
  }
  path[5].t = path[4].t + 0.04;
  path[5].p = path[4].p + Vector3(0.1, 0.02, 0.0);
  path[5].action = Action::kReachGoal;
  for (std::size_t l = 1; l < 5; ++l) {
    path[l].action = Action::kForward;
  }
  DreamConfig config;
  config.qp_fallback = false;
  TrajectoryOptimizer optimizer(config, 2);
  const DreamSearch search;
  const std::vector<DynamicObstacle> none;
  OptimizationInput in;
  in.path = &path;
  in.models = &search.models();
  in.obstacles = &map;
  in.dynamic = &none;
  in.state = {start, velocity, Vector3(0.5, -0.2, 0.0)};
  in.shape = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.25));
  in.positions = AlignedBox(Vector3(-25, -25, 0), Vector3(25, 25, 6));
  in.max_derivative = {10.0, 15.0};
  const OptimizationResult r = optimizer.optimize(in, core::StopCondition{});
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  EXPECT_EQ(r.solver_status, qp::Status::kOptimal);
  EXPECT_FALSE(r.fallback_solve);
  EXPECT_GT(r.static_planes, 0);
  EXPECT_LE(r.max_violation, 1e-6);
  ASSERT_EQ(r.trajectory.size(), 5U);
  EXPECT_NEAR(r.trajectory.piece(4).duration(), 0.04, 1e-12);
  for (int k = 0; k <= 2; ++k) {
    EXPECT_LT((r.trajectory.derivative(0.0, k) - in.state[static_cast<std::size_t>(k)]).norm(), 1e-9);
  }
  EXPECT_LT(r.trajectory.continuityError(2), 1e-9);
  EXPECT_LE(worstAxisLimit(r.trajectory, in.max_derivative), 1e-6);
  // Every plane holds on every control point of its piece, in world coordinates.
  for (std::size_t l = 0; l < r.constraints.size(); ++l) {
    for (const PieceConstraint& c : r.constraints[l]) {
      for (const Vector3& p : r.trajectory.piece(l).controlPoints()) {
        EXPECT_LE(c.plane.signedDistance(p), 1e-6);
      }
    }
  }
  EXPECT_TRUE(std::isnan(testing::firstObstacleHit(r.trajectory, in.shape, map, 0.0, r.trajectory.duration())));
}

TEST(DreamPlanner, TimeLimitGivesABestEffortPlan) {
  // A long wall in front of the goal and a budget of one expansion: the plan still exists.
  map::ObstacleMap map(0.5);
  map.addBox(AlignedBox(Vector3(3.0, -8.0, 0.0), Vector3(3.5, 8.0, 6.0)));
  const Vector3 start(0, 0, 2);
  RobotTask task = makeTask(start, Vector3(7, 0, 2));
  DreamConfig config;
  config.max_expansions = 1;
  DreamPlanner planner(task, config);
  Snapshot s = atRest(start, 2);
  s.obstacles = &map;
  const PlanResult r = planner.plan(s);
  EXPECT_EQ(planner.lastDiagnostics().search_status, SearchStatus::kBestEffort);
  EXPECT_TRUE(r.ok()) << r.message;
}

TEST(DreamPlanner, IsRegisteredWithSvmDsht) {
  const PlannerEntry* e = findPlanner("dream");
  ASSERT_NE(e, nullptr);
  ASSERT_TRUE(e->dsht_separator.has_value());
  EXPECT_EQ(*e->dsht_separator, dsht::SeparatorKind::kSvm);
  YAML::Node params;
  params["teammate_horizon"] = 0.5;
  const auto loaded = e->load(params, "planner.dream", PlannerContext{});
  EXPECT_EQ(loaded->describe()["teammate_horizon"].as<double>(), 0.5);
  YAML::Node bad;
  bad["no_such_key"] = 1;
  EXPECT_THROW((void)e->load(bad, "planner.dream", PlannerContext{}), core::ConfigError);
}

}  // namespace
}  // namespace mrnav::planning::dream
