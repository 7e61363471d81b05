#include "collision/separating_hyperplane.hpp"
#include "geometry/convex_polytope.hpp"
#include "planning/rlss/trajectory_optimization.hpp"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <numeric>

namespace mrnav::planning::rlss {
namespace {

using geometry::AlignedBox;

const AlignedBox kShape = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));
const AlignedBox kWorkspace(Vector3(-25, -25, 0), Vector3(25, 25, 5));

/// A discrete path through a few columns with two robots near the start.
struct OptimizationWorld {
  map::ObstacleMap map{0.5};
  std::vector<SensedRobot> robots;
  FreeSpace free;
  BestEffortAStar astar;
  DiscretePath path;
  std::vector<Vector3> state;

  explicit OptimizationWorld(int continuity, const Vector3& velocity = Vector3(1.0, 0.2, 0.0)) {
    for (const Vector3& c : {Vector3(1.5, 0.0, 0), Vector3(3.0, 1.0, 0), Vector3(3.0, -1.5, 0),
                             Vector3(4.5, 0.5, 0)}) {
      map.addBox(AlignedBox(c + Vector3(-0.25, -0.25, 0), c + Vector3(0.25, 0.25, 5)));
    }
    const Vector3 p(0, 0, 2);
    robots.push_back({RobotId{1},
                      AlignedBox::fromCenterSize(Vector3(0.2, 0.5, 2), Vector3::Constant(0.2)),
                      Vector3(0.2, 0.5, 2)});
    robots.push_back({RobotId{2},
                      AlignedBox::fromCenterSize(Vector3(-0.6, -0.1, 2.1), Vector3::Constant(0.2)),
                      Vector3(-0.6, -0.1, 2.1)});
    robots.push_back({RobotId{3},
                      AlignedBox::fromCenterSize(Vector3(-4, 0, 2), Vector3::Constant(0.2)),
                      Vector3(-4, 0, 2)});
    std::vector<AlignedBox> boxes;
    for (const SensedRobot& r : robots) {
      boxes.push_back(r.shape);
    }
    free.reset(&map, boxes, kShape, positionBounds(kWorkspace, kShape, 1e-4, p), 0.77);
    DiscretePlanningInput in;
    in.position = p;
    in.goal = Vector3(6, 0, 2);
    in.goal_time = 3.0;
    in.max_speed = 3.67;
    path = planDiscretePath(free, astar, in, RlssConfig{}, core::StopCondition()).path;
    state.assign(static_cast<std::size_t>(continuity) + 1, Vector3::Zero());
    state[0] = p;
    if (continuity >= 1) {
      state[1] = velocity;
    }
  }
  OptimizationInput input() const {
    OptimizationInput in;
    in.path = &path;
    in.robots = &robots;
    in.obstacles = &map;
    in.state = state;
    in.shape = kShape;
    in.workspace = kWorkspace;
    return in;
  }
};

TEST(RlssTrajectoryOptimization, GeneratesRobotPlanesOnTheFirstPieceOnly) {
  OptimizationWorld w(1);
  TrajectoryOptimizer opt(RlssConfig{}, 1);
  const ConstraintReport report = opt.setConstraints(w.input());
  ASSERT_TRUE(report.ok()) << report.message;
  EXPECT_EQ(report.robot_planes, 2);  // robot 3 is farther than r~ = 2 m
  ASSERT_EQ(opt.pieces(), w.path.durations.size());
  for (std::size_t i = 0; i < opt.pieces(); ++i) {
    for (const PieceConstraint& c : opt.constraints()[i]) {
      EXPECT_TRUE(i == 0 || !c.robot) << "robot plane on piece " << i;
      EXPECT_NEAR(c.plane.normal().norm(), 1.0, 1e-12);
      EXPECT_GE(c.tightening, 0.0);
    }
  }
  EXPECT_GT(report.obstacle_planes, 0);
  EXPECT_LE(report.merged_boxes, report.candidate_boxes);
}

TEST(RlssTrajectoryOptimization, ObstaclePlanesCoverExactlyTheObstaclesWithinCheckDistance) {
  OptimizationWorld w(1);
  RlssConfig config;
  config.preset = RlssPreset::kDissertation;  // unmerged boxes, o~ on every piece
  config = effectiveConfig(config);
  TrajectoryOptimizer opt(config, 1);
  ASSERT_TRUE(opt.setConstraints(w.input()).ok());
  for (std::size_t i = 0; i < opt.pieces(); ++i) {
    const geometry::ConvexPolytope zeta =
        geometry::sweep(kShape, w.path.endpoints[i], w.path.endpoints[i + 1]);
    int expected = 0;
    for (const map::ObstacleBox& o : w.map.boxes()) {
      expected += collision::svm(zeta, o.box).margin <= config.obstacle_check_distance ? 1 : 0;
    }
    int planes = 0;
    for (const PieceConstraint& c : opt.constraints()[i]) {
      planes += c.robot ? 0 : 1;
    }
    EXPECT_EQ(planes, expected) << "piece " << i;
  }
}

/// A robot at 3.67 m/s heading for a wall 1.4 m ahead (beyond o~ = 1 m), on the stop-in-cell
/// hold path p, p, p.
struct WallAhead {
  map::ObstacleMap map{0.5};
  DiscretePath hold;
  OptimizationInput in;
  WallAhead() {
    map.addBox(AlignedBox(Vector3(1.5, -2, 0), Vector3(2.0, 2, 5)));
    const Vector3 p(0, 0, 2);
    hold.endpoints = {p, p, p};
    hold.durations = {1.0, 2.0};
    in.path = &hold;
    in.obstacles = &map;
    in.state = {p, Vector3(3.67, 0, 0), Vector3::Zero()};
    in.shape = kShape;
    in.workspace = kWorkspace;
    in.end_at_rest = true;
  }
  static double farthestX(const splines::PiecewiseBezier& f) {
    double x = -1e9;
    for (double t = 0.0; t <= f.duration(); t += 0.01) {
      x = std::max(x, f.eval(t).x());
    }
    return x;
  }
};

TEST(RlssTrajectoryOptimization, PiecesAtRestLookOutToTheBrakingDistance) {
  // Braking distance 3.67^2 / (2 * 4.88) + 3.67 * 0.1 = 1.75 m > 1.4 m: both hold pieces get
  // the wall's plane up front.
  const WallAhead w;
  for (bool extend : {false, true}) {
    RlssConfig config;
    config.obstacle_braking_reach = extend;
    TrajectoryOptimizer opt(config, 2, 4.88);
    const ConstraintReport report = opt.setConstraints(w.in);
    ASSERT_TRUE(report.ok()) << report.message;
    EXPECT_EQ(report.obstacle_planes, extend ? 2 : 0);
    EXPECT_NEAR(report.first_piece_obstacle_reach, extend ? 3.67 * 3.67 / 9.76 + 0.367 : 1.0,
                1e-9);
  }
}

TEST(RlssTrajectoryOptimization, CoverCheckAddsThePlanesOfObstaclesAPieceReaches) {
  // Without the braking reach no plane covers the wall. Without the cover check the stop runs
  // into it; with it the wall's planes are added, the QP is solved again and the stop is short.
  const WallAhead w;
  for (bool cover : {false, true}) {
    RlssConfig config;
    config.obstacle_braking_reach = false;
    config.obstacle_cover_check = cover;
    TrajectoryOptimizer opt(config, 2, 4.88);
    ASSERT_TRUE(opt.setConstraints(w.in).ok());
    const OptimizationResult solved = opt.solve(w.hold.durations);
    ASSERT_TRUE(solved.ok()) << solved.message;
    const double front = WallAhead::farthestX(solved.trajectory) + 0.1;
    if (cover) {
      EXPECT_GE(solved.added_obstacle_planes, 1);
      EXPECT_GE(solved.solves, 2);
      EXPECT_LT(front, 1.5);
    } else {
      EXPECT_EQ(solved.added_obstacle_planes, 0);
      EXPECT_EQ(solved.solves, 1);
      EXPECT_GT(front, 1.5) << "the scenario must reach the wall without the check";
    }
  }
}

TEST(RlssTrajectoryOptimization, TheDiscretePathSatisfiesEveryConstraint) {
  // Remark 2: the segments themselves are feasible for the kinematic constraints.
  OptimizationWorld w(2);
  TrajectoryOptimizer opt(RlssConfig{}, 2);
  ASSERT_TRUE(opt.setConstraints(w.input()).ok());
  for (std::size_t i = 0; i < opt.pieces(); ++i) {
    for (int k = 0; k <= 20; ++k) {
      const Vector3 x =
          w.path.endpoints[i] + (w.path.endpoints[i + 1] - w.path.endpoints[i]) * (k / 20.0);
      for (const PieceConstraint& c : opt.constraints()[i]) {
        EXPECT_LE(c.plane.signedDistance(x), -c.tightening + 1e-12) << "piece " << i;
      }
      EXPECT_TRUE(opt.positionBounds().contains(x));
    }
  }
}

TEST(RlssTrajectoryOptimization, QpObeysEveryHyperplaneAtEveryControlPoint) {
  for (int c : {1, 2}) {
    OptimizationWorld w(c);
    if (c == 2) {
      w.state[2] = Vector3(-0.5, 0.3, 0.2);
    }
    TrajectoryOptimizer opt(RlssConfig{}, c);
    const ConstraintReport report = opt.setConstraints(w.input());
    ASSERT_TRUE(report.ok());
    const OptimizationResult r = opt.solve(w.path.durations);
    ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
    ASSERT_EQ(r.trajectory.size(), opt.pieces());
    // Control points plus one slack per robot plane (one-sided preferred distance; no braking
    // reserve without gamma_2).
    EXPECT_EQ(r.variables, static_cast<int>(opt.pieces()) * 13 * 3 + report.robot_planes);
    for (std::size_t i = 0; i < opt.pieces(); ++i) {
      EXPECT_DOUBLE_EQ(r.trajectory.piece(i).duration(), w.path.durations[i]);
      for (const Vector3& point : r.trajectory.piece(i).controlPoints()) {
        for (const PieceConstraint& pc : opt.constraints()[i]) {
          EXPECT_LE(pc.plane.signedDistance(point), 1e-6) << "piece " << i;
        }
        EXPECT_TRUE(AlignedBox(opt.positionBounds()).inflated(1e-6).contains(point));
      }
    }
    for (int k = 0; k <= c; ++k) {
      EXPECT_LT((r.trajectory.derivative(0.0, k) - w.state[static_cast<std::size_t>(k)]).norm(),
                1e-9)
          << k;
    }
    EXPECT_LT(r.trajectory.continuityError(c), 1e-9);
  }
}

TEST(RlssTrajectoryOptimization, ReusesItsPlanesForLongerDurations) {
  OptimizationWorld w(2);
  TrajectoryOptimizer opt(RlssConfig{}, 2);
  ASSERT_TRUE(opt.setConstraints(w.input()).ok());
  const auto planes = opt.constraints();
  std::vector<double> durations = w.path.durations;
  for (int i = 0; i < 4; ++i) {
    for (double& t : durations) {
      t *= 1.2;
    }
    const OptimizationResult r = opt.solve(durations);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_NEAR(r.trajectory.duration(), std::accumulate(durations.begin(), durations.end(), 0.0),
                1e-9);
  }
  ASSERT_EQ(opt.constraints().size(), planes.size());
  for (std::size_t i = 0; i < planes.size(); ++i) {
    ASSERT_EQ(opt.constraints()[i].size(), planes[i].size());
  }
}

TEST(RlssTrajectoryOptimization, PreferredDistanceTermPushesAwayFromCloseRobots) {
  OptimizationWorld w(1, Vector3::Zero());
  w.robots.resize(1);
  w.robots[0].position = Vector3(0.35, 0, 2);
  w.robots[0].shape = AlignedBox::fromCenterSize(w.robots[0].position, Vector3::Constant(0.2));
  DiscretePath hold;
  hold.endpoints = {w.state[0], w.state[0]};
  hold.durations = {0.11};
  w.path = hold;
  RlssConfig with;
  RlssConfig without;
  without.preferred_distance_cost = false;
  TrajectoryOptimizer a(with, 1);
  TrajectoryOptimizer b(without, 1);
  ASSERT_TRUE(a.setConstraints(w.input()).ok());
  ASSERT_TRUE(b.setConstraints(w.input()).ok());
  const OptimizationResult ra = a.solve(hold.durations);
  const OptimizationResult rb = b.solve(hold.durations);
  ASSERT_TRUE(ra.ok() && rb.ok()) << ra.message << rb.message;
  EXPECT_LT(ra.trajectory.eval(0.1).x(), rb.trajectory.eval(0.1).x() - 1e-6);
}

/// A robot at p = (0, 0, 2) facing one teammate on +x at centre distance `gap + 0.2`, moving
/// towards it at `speed`, with a discrete path that goes straight through the teammate's side
/// (the first piece is the only one the teammate constrains).
struct HeadOn : OptimizationWorld {
  HeadOn(double gap, double speed) : OptimizationWorld(1, Vector3(speed, 0, 0)) {
    map = mrnav::map::ObstacleMap(0.5);
    robots.resize(1);
    robots[0].position = Vector3(gap + 0.2, 0, 2);
    robots[0].shape = AlignedBox::fromCenterSize(robots[0].position, Vector3::Constant(0.2));
    path.endpoints = {state[0], state[0], Vector3(3, 0, 2)};
    path.durations = {0.11, 3.0 / 3.67};
  }
};

TEST(RlssTrajectoryOptimization, BrakingReserveSlowsTheApproachToATeammatePlane) {
  // g0 = 0.5 m to the buffered plane, reserve bound sqrt(2 * 1.464 * 0.5) = 1.21 m/s > 1.1 m/s.
  const HeadOn w(1.2, 1.1);
  RlssConfig with;
  RlssConfig without;
  without.braking_reserve = false;
  TrajectoryOptimizer a(with, 1, 4.88);
  TrajectoryOptimizer b(without, 1, 4.88);
  ASSERT_TRUE(a.setConstraints(w.input()).ok());
  ASSERT_TRUE(b.setConstraints(w.input()).ok());
  const OptimizationResult ra = a.solve(w.path.durations);
  const OptimizationResult rb = b.solve(w.path.durations);
  ASSERT_TRUE(ra.ok() && rb.ok()) << ra.message << rb.message;
  // The plane is the bisector x = 0.6 buffered by 0.1: x <= 0.5. At delta-t the reserve asks for
  // v_x <= sqrt(2 * 0.3 * 4.88 * (0.5 - x)) (up to its slack) and the plain QP does not care.
  const double xa = ra.trajectory.eval(0.1).x();
  const double va = ra.trajectory.derivative(0.1, 1).x();
  const double vb = rb.trajectory.derivative(0.1, 1).x();
  EXPECT_LT(va, vb - 0.1) << "with " << va << " without " << vb;
  // Soft: a small excess remains (weight 1000 against the endpoint pull).
  EXPECT_LE(va, std::sqrt(2.0 * 0.3 * 4.88 * std::max(0.5 - xa, 0.0)) + 0.15);
  EXPECT_GT(rb.trajectory.derivative(0.1, 1).x(), std::sqrt(2.0 * 0.3 * 4.88 * (0.5 - xa)));
  // Already faster than the bound (3 m/s): only a deceleration of 0.3 gamma_2 over delta-t is
  // asked for, which the limits allow.
  const HeadOn fast(1.2, 3.0);
  ASSERT_TRUE(a.setConstraints(fast.input()).ok());
  const OptimizationResult rf = a.solve(fast.path.durations);
  ASSERT_TRUE(rf.ok()) << rf.message;
  EXPECT_LE(rf.trajectory.derivative(0.1, 1).x(), 3.0 - 0.3 * 4.88 * 0.1 + 0.02);
  // Without gamma_2 (or with continuity 0) the term is not built.
  TrajectoryOptimizer c(with, 1);
  ASSERT_TRUE(c.setConstraints(w.input()).ok());
  const OptimizationResult rc = c.solve(w.path.durations);
  ASSERT_TRUE(rc.ok()) << rc.message;
  EXPECT_EQ(rc.variables, rb.variables);
  EXPECT_EQ(ra.variables, rb.variables + 1);
}

TEST(RlssTrajectoryOptimization, OneSidedPreferredDistanceLeavesFarRobotsAlone) {
  // Teammate 1.8 m away on +x, robot at rest, a path that stays put: the text's two-sided term
  // pulls the robot towards the preferred plane 0.6 m inside the BSVM; the one-sided term does not.
  HeadOn w(1.6, 0.0);
  DiscretePath hold;
  hold.endpoints = {w.state[0], w.state[0]};
  hold.durations = {0.11};
  w.path = hold;
  RlssConfig one;
  RlssConfig two;
  two.preferred_distance_mode = PreferredDistanceMode::kTwoSided;
  two.preferred_distance_weight = 30.0;
  TrajectoryOptimizer a(one, 1, 4.88);
  TrajectoryOptimizer b(two, 1, 4.88);
  ASSERT_TRUE(a.setConstraints(w.input()).ok());
  ASSERT_TRUE(b.setConstraints(w.input()).ok());
  const OptimizationResult ra = a.solve(hold.durations);
  const OptimizationResult rb = b.solve(hold.durations);
  ASSERT_TRUE(ra.ok() && rb.ok()) << ra.message << rb.message;
  EXPECT_NEAR(ra.trajectory.eval(0.1).x(), 0.0, 1e-6);
  EXPECT_GT(rb.trajectory.eval(0.1).x(), 1e-4);
  // Closer than p~ both push away.
  HeadOn near(0.3, 0.0);
  near.path = hold;
  ASSERT_TRUE(a.setConstraints(near.input()).ok());
  const OptimizationResult rn = a.solve(hold.durations);
  ASSERT_TRUE(rn.ok()) << rn.message;
  EXPECT_LT(rn.trajectory.eval(0.1).x(), -1e-4);
}

TEST(RlssTrajectoryOptimization, SoftRobotPlanesTradeIntrusionForFeasibility) {
  // 2 cm gap, 3 m/s towards the teammate: P1 = p + v T1 / h lies 2.75 cm ahead, beyond the
  // buffered plane 1 cm away, so the hard QP is infeasible; soft planes give a solution that
  // crosses the plane by about the unavoidable amount.
  const HeadOn w(0.02, 3.0);
  TrajectoryOptimizer opt(RlssConfig{}, 1, 4.88);
  ASSERT_TRUE(opt.setConstraints(w.input()).ok());
  const OptimizationResult hard = opt.solve(w.path.durations);
  EXPECT_FALSE(hard.ok());
  opt.setSoftRobotPlanes(true);
  const OptimizationResult soft = opt.solve(w.path.durations);
  ASSERT_TRUE(soft.ok()) << soft.message;
  EXPECT_GT(soft.robot_plane_intrusion, 0.005);
  EXPECT_LT(soft.robot_plane_intrusion, 0.2);
  EXPECT_LE(soft.max_violation, RlssConfig{}.qp.feasibility_tolerance);
  // setConstraints() makes the planes hard again.
  ASSERT_TRUE(opt.setConstraints(w.input()).ok());
  EXPECT_FALSE(opt.solve(w.path.durations).ok());
}

TEST(RlssTrajectoryOptimization, StateFixedControlPointsMayLieInTheTighteningNotBeyondThePlane) {
  // 2 cm gap: the buffered teammate plane is x <= 0.01, tightened by 1e-4 to x <= 0.0099. With
  // c = 1 the state fixes P1 = p + v T1 / h. At v = 0.00995 h / T1, P1 lies inside the tightening
  // band: the row of P1 constrains nothing (the state fixes it), so the QP must not be
  // infeasible for it. 1e-4 m beyond the plane it is a real intrusion and stays infeasible.
  const double h = RlssConfig{}.bezier_degree;
  const auto solveAt = [&](double p1_x) {
    const HeadOn w(0.02, p1_x * h / 0.11);
    TrajectoryOptimizer opt(RlssConfig{}, 1, 4.88);
    EXPECT_TRUE(opt.setConstraints(w.input()).ok());
    return opt.solve(w.path.durations);
  };
  const OptimizationResult inside = solveAt(0.00995);
  ASSERT_TRUE(inside.ok()) << inside.message;
  EXPECT_NEAR(inside.trajectory.pieces().front().controlPoints()[1].x(), 0.00995, 1e-12);
  EXPECT_LE(inside.max_violation, RlssConfig{}.qp.feasibility_tolerance);
  EXPECT_FALSE(solveAt(0.0101).ok());
}

TEST(RlssTrajectoryOptimization, VelocityAwareObstaclePlanesAskLeastBraking) {
  // 2 m/s along +x past the corner of an obstacle ahead on the left: the SVM between the robot
  // box and the obstacle points mostly along +x (it would ask 2^2 / (2 * 0.1) = 20 m/s^2 of
  // braking), while the plane y <= 0.15 through the obstacle's face asks none.
  const Vector3 p = Vector3::Zero();
  const Vector3 v(2.0, 0.0, 0.0);
  const AlignedBox obstacle(Vector3(0.3, 0.15, -1.0), Vector3(0.8, 0.65, 1.0));
  const AlignedBox body = kShape.translated(p);
  const collision::Separation sep = collision::svm(body, obstacle);
  ASSERT_EQ(sep.status, collision::SeparationStatus::kSeparated);
  ASSERT_GT(sep.plane.normal().x(), 0.9);
  const double limit = 0.3 * 4.88;
  const geometry::Hyperplane chosen =
      velocityAwareObstaclePlane(sep.plane, kShape, body, p, v, obstacle, limit);
  EXPECT_TRUE(chosen.normal().isApprox(Vector3::UnitY(), 1e-12)) << chosen.normal().transpose();
  EXPECT_NEAR(chosen.offset(), -0.15, 1e-12);
  // It separates: the robot box on the negative side, the obstacle on the positive side.
  for (int corner = 0; corner < 8; ++corner) {
    const Vector3 sel((corner & 1) != 0, (corner & 2) != 0, (corner & 4) != 0);
    const Vector3 b = body.min() + sel.cwiseProduct(body.max() - body.min());
    const Vector3 o = obstacle.min() + sel.cwiseProduct(obstacle.max() - obstacle.min());
    EXPECT_LE(chosen.signedDistance(b), 1e-12);
    EXPECT_GE(chosen.signedDistance(o), -1e-12);
  }
  // Moving away, or slowly enough for the SVM: the SVM is kept (Alg. 3).
  EXPECT_EQ(velocityAwareObstaclePlane(sep.plane, kShape, body, p, -v, obstacle, limit), sep.plane);
  EXPECT_EQ(velocityAwareObstaclePlane(sep.plane, kShape, body, p, Vector3(0.2, 0, 0), obstacle,
                                       limit),
            sep.plane);
  // A swept region reaching past the obstacle's face along y cannot use the face plane.
  const AlignedBox sweep(body.min(), body.max() + Vector3(0, 1, 0));
  const geometry::Hyperplane swept =
      velocityAwareObstaclePlane(sep.plane, kShape, sweep, p, v, obstacle, limit);
  EXPECT_FALSE(swept.normal().isApprox(Vector3::UnitY(), 1e-6));
  // Head-on at a wall, the face plane x <= 0.3 (snapped, the most room) is chosen.
  const AlignedBox wall(Vector3(0.3, -1.0, -1.0), Vector3(0.5, 1.0, 1.0));
  const collision::Separation head_on = collision::svm(body, wall);
  const geometry::Hyperplane face =
      velocityAwareObstaclePlane(head_on.plane, kShape, body, p, v, wall, limit);
  EXPECT_TRUE(face.normal().isApprox(Vector3::UnitX(), 1e-12));
  EXPECT_NEAR(face.offset(), -0.3, 1e-12);
  // Sliding past a corner whose x-range the robot box still overlaps by 2 cm, at (-0.8, -0.9)
  // m/s: the SVM and the only face plane are y >= -0.15, which is kept.
  const AlignedBox corner_box(Vector3(0.08, -1.0, -1.0), Vector3(1.0, -0.15, 1.0));
  const Vector3 slide(-0.8, -0.9, 0.0);
  const collision::Separation below = collision::svm(body, corner_box);
  ASSERT_EQ(below.status, collision::SeparationStatus::kSeparated);
  ASSERT_TRUE(below.plane.normal().isApprox(-Vector3::UnitY(), 1e-9));
  EXPECT_TRUE(velocityAwareObstaclePlane(below.plane, kShape, body, p, slide, corner_box, limit)
                  .normal()
                  .isApprox(-Vector3::UnitY(), 1e-9));
}

TEST(RlssTrajectoryOptimization, StateFixedControlPointsMayLeaveTheBufferedWorkspace) {
  // At the buffered ceiling (z <= 4.9 - 1e-4) rising at 1 cm/s: P1 = p + v T1 / h lies above
  // the bound whatever the QP does; its bound is widened to contain it, the others are not.
  DiscretePath path;
  const Vector3 p(0, 0, 4.89995);
  path.endpoints = {p, p, p + Vector3(1.0, 0, 0)};
  path.durations = {0.11, 1.0 / 3.67};
  OptimizationInput in;
  in.path = &path;
  in.state = {p, Vector3(1.0, 0, 0.01), Vector3::Zero()};
  in.shape = kShape;
  in.workspace = kWorkspace;
  TrajectoryOptimizer opt(RlssConfig{}, 2, 4.88);
  ASSERT_TRUE(opt.setConstraints(in).ok());
  const double top = opt.positionBounds().max().z();
  ASSERT_LT(top, p.z() + 0.01 * 0.11 / 12.0);
  const OptimizationResult r = opt.solve(path.durations);
  ASSERT_TRUE(r.ok()) << r.message;
  const Points& first = r.trajectory.piece(0).controlPoints();
  EXPECT_GT(first[1].z(), top);
  for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
    const Points& cps = r.trajectory.piece(i).controlPoints();
    for (std::size_t j = (i == 0 ? 3 : 0); j < cps.size(); ++j) {
      EXPECT_LE(cps[j].z(), top + 1e-6) << "piece " << i << " point " << j;
    }
  }
}

TEST(RlssTrajectoryOptimization, BrakingFrameIsOrthonormalAlongTheVelocity) {
  for (const Vector3& v : {Vector3(3, 0, 0), Vector3(-1, 2, 0.5), Vector3(0, 0, -2),
                           Vector3(0, 0, 0)}) {
    const Matrix3 f = brakingFrame(v);
    EXPECT_TRUE((f.transpose() * f).isApprox(Matrix3::Identity(), 1e-12)) << v.transpose();
    EXPECT_NEAR(f.determinant(), 1.0, 1e-12);
    const Vector3 u = v.isZero() ? Vector3::UnitX() : Vector3(v.normalized());
    EXPECT_TRUE(f.col(0).isApprox(u, 1e-12)) << v.transpose();
  }
}

TEST(RlssTrajectoryOptimization, SoftStopBrakesWithMostOfGammaTwoWithinTheLimit) {
  // 3 m/s head-on towards a teammate 0.5 m away on the stop-in-cell path: the soft stop brakes
  // along x harder than an axis box inscribed in the gamma_2 ball allows (gamma_2 / sqrt(3)),
  // and the acceleration stays within gamma_2.
  HeadOn w(0.5, 3.0);
  w.path.endpoints = {w.state[0], w.state[0], w.state[0]};
  w.path.durations = {0.11, 2.0 * 3.0 / 4.88};
  TrajectoryOptimizer opt(RlssConfig{}, 1, 4.88);
  ASSERT_TRUE(opt.setConstraints(w.input()).ok());
  opt.setSoftRobotPlanes(true, 4.88);
  const OptimizationResult soft = opt.solve(w.path.durations);
  ASSERT_TRUE(soft.ok()) << soft.message;
  double hardest = 0.0;
  for (double t = 0.0; t <= soft.trajectory.duration(); t += 0.005) {
    const Vector3 a = soft.trajectory.derivative(t, 2);
    EXPECT_LE(a.norm(), 4.88 * (1.0 + 1e-9)) << "t = " << t;
    hardest = std::max(hardest, -a.x());
  }
  EXPECT_GT(hardest, 4.88 / std::sqrt(3.0) + 0.5);
}

TEST(RlssTrajectoryOptimization, ReportsOverlapsAndMisuse) {
  OptimizationWorld w(1);
  TrajectoryOptimizer opt(RlssConfig{}, 1);
  EXPECT_EQ(opt.solve(w.path.durations).status, OptimizationStatus::kNoConstraints);
  w.robots[0].shape =
      AlignedBox::fromCenterSize(w.state[0] + Vector3(0.05, 0, 0), Vector3::Constant(0.2));
  EXPECT_EQ(opt.setConstraints(w.input()).status, ConstraintStatus::kOverlap);
  OptimizationInput bad = w.input();
  bad.state.pop_back();
  EXPECT_EQ(opt.setConstraints(bad).status, ConstraintStatus::kInvalidInput);
  EXPECT_THROW(TrajectoryOptimizer(RlssConfig{}, 6), std::invalid_argument);
}

TEST(RlssTrajectoryOptimization, HonoursAnExpiredStopCondition) {
  OptimizationWorld w(1);
  TrajectoryOptimizer opt(RlssConfig{}, 1);
  ASSERT_TRUE(opt.setConstraints(w.input()).ok());
  EXPECT_EQ(
      opt.solve(w.path.durations, core::StopCondition::after(std::chrono::nanoseconds(0))).status,
      OptimizationStatus::kStopped);
}

}  // namespace
}  // namespace mrnav::planning::rlss
