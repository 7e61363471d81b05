#include "planning/rlss/discrete_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <random>

namespace mrnav::planning::rlss {
namespace {

using geometry::AlignedBox;

const AlignedBox kShape = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));

struct SearchWorld {
  map::ObstacleMap map{0.5};
  std::vector<AlignedBox> robots;
  AlignedBox workspace{Vector3(-10, -10, 0), Vector3(10, 10, 4)};
  FreeSpace free;
  BestEffortAStar astar;

  FreeSpace& freeSpace(const Vector3& start) {
    free.reset(&map, robots, kShape, positionBounds(workspace, kShape, 1e-4, start), 0.77);
    return free;
  }
  void wall(double x, double y_lo, double y_hi) {
    map.addBox(AlignedBox(Vector3(x, y_lo, 0), Vector3(x + 0.5, y_hi, 4)));
  }
};

/// Lemma 3: ((ROTATE)(FORWARD)+)*(REACHGOAL){0,1}.
void expectLemma3Form(const std::vector<SearchAction>& actions) {
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const SearchActionType t = actions[i].type;
    if (i == 0) {
      EXPECT_NE(t, SearchActionType::kForward) << "the first action cannot be FORWARD";
    }
    if (t == SearchActionType::kRotate) {
      ASSERT_LT(i + 1, actions.size()) << "ROTATE must be followed by FORWARD";
      EXPECT_EQ(actions[i + 1].type, SearchActionType::kForward);
    }
    if (t == SearchActionType::kReachGoal) {
      EXPECT_EQ(i + 1, actions.size()) << "nothing may follow REACHGOAL";
    }
  }
}

/// Table 4.1 cost of an action sequence.
double planCost(const Vector3& start, const Vector3& goal, double step,
                const std::vector<SearchAction>& actions) {
  double cost = 0.0;
  Vector3 position = start;
  int direction = kZeroDirection;
  for (const SearchAction& a : actions) {
    switch (a.type) {
      case SearchActionType::kRotate:
        cost += 1.0;
        direction = a.direction;
        break;
      case SearchActionType::kForward:
        cost += directionVector(direction).cast<double>().norm();
        position += step * directionVector(direction).cast<double>();
        break;
      case SearchActionType::kReachGoal:
        cost += 1.0 + (position - goal).norm() / step;
        break;
    }
  }
  return cost;
}

TEST(RlssSearchGrid, IndexesCellsWithFloorAtNegativeCoordinates) {
  const SearchGrid grid{Vector3(0.3, -0.2, 1.0), 1.0};
  EXPECT_EQ(grid.cellOf(grid.origin), Eigen::Vector3i::Zero());
  EXPECT_EQ(grid.cellOf(grid.origin + Vector3(-1.5, -0.5, 0.49)), Eigen::Vector3i(-1, 0, 0));
  EXPECT_EQ(grid.cellOf(grid.origin + Vector3(-1.51, -2.5, 1.5)), Eigen::Vector3i(-2, -2, 2));
  for (int i = -3; i <= 3; ++i) {
    const Eigen::Vector3i c(i, -i, 2 * i);
    EXPECT_EQ(grid.cellOf(grid.center(c)), c);
  }
}

TEST(RlssCollisionQueries, SweptBoxTestIsExactAndClosed) {
  const AlignedBox obstacle(Vector3(1, -0.5, -0.5), Vector3(2, 0.5, 0.5));
  EXPECT_TRUE(sweptBoxIntersects(kShape, Vector3(0, 0, 0), Vector3(3, 0, 0), obstacle));
  EXPECT_FALSE(sweptBoxIntersects(kShape, Vector3(0, 0, 0), Vector3(0.85, 0, 0), obstacle));
  EXPECT_TRUE(
      sweptBoxIntersects(kShape, Vector3(0, 0, 0), Vector3(0.9, 0, 0), obstacle));  // touching
  EXPECT_FALSE(sweptBoxIntersects(kShape, Vector3(0, 0.7, 0), Vector3(3, 0.7, 0), obstacle));
  EXPECT_TRUE(sweptBoxIntersects(kShape, Vector3(0, 1.5, 0), Vector3(3, -1.5, 0), obstacle));
  // Diagonal that passes the corner region: compare with dense sampling of the swept shape.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 3.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Vector3 a(u(rng), u(rng) - 1.0, u(rng) - 1.0);
    const Vector3 b(u(rng), u(rng) - 1.0, u(rng) - 1.0);
    bool sampled = false;
    for (int k = 0; k <= 4000 && !sampled; ++k) {
      sampled = kShape.translated(a + (b - a) * (k / 4000.0)).intersects(obstacle);
    }
    if (sampled) {
      EXPECT_TRUE(sweptBoxIntersects(kShape, a, b, obstacle));
    }
  }
}

TEST(RlssCollisionQueries, MergingAdjacentBoxesKeepsTheirUnion) {
  std::vector<AlignedBox> boxes;
  for (int z = 0; z < 4; ++z) {
    boxes.emplace_back(Vector3(0, 0, 0.5 * z), Vector3(0.5, 0.5, 0.5 * (z + 1)));
    boxes.emplace_back(Vector3(0.5, 0, 0.5 * z), Vector3(1.0, 0.5, 0.5 * (z + 1)));
  }
  boxes.emplace_back(Vector3(3, 3, 0), Vector3(3.5, 3.5, 0.5));
  boxes.emplace_back(Vector3(3, 3, 1.0), Vector3(3.5, 3.5, 1.5));  // a gap: must stay apart
  double volume = 0.0;
  for (const AlignedBox& b : boxes) {
    volume += b.volume();
  }
  mergeAdjacentBoxes(boxes);
  ASSERT_EQ(boxes.size(), 3U);
  double merged_volume = 0.0;
  for (const AlignedBox& b : boxes) {
    merged_volume += b.volume();
  }
  EXPECT_NEAR(merged_volume, volume, 1e-12);
  EXPECT_NE(std::find(boxes.begin(), boxes.end(), AlignedBox(Vector3(0, 0, 0), Vector3(1, 0.5, 2))),
            boxes.end());
}

TEST(RlssBestEffortAStar, ConnectsAVisibleGoalWithOneReachGoal) {
  SearchWorld w;
  const Vector3 start(0.1, -0.3, 1.0);
  const Vector3 goal(6.0, 2.0, 2.0);
  const SearchResult r =
      w.astar.search(w.freeSpace(start), start, goal, 0.77, 1000, core::StopCondition());
  EXPECT_EQ(r.status, SearchStatus::kReachedGoal);
  ASSERT_EQ(r.actions.size(), 1U);
  EXPECT_EQ(r.actions[0].type, SearchActionType::kReachGoal);
  EXPECT_NEAR(r.cost, 1.0 + (goal - start).norm() / 0.77, 1e-12);
  EXPECT_EQ(extractSegments(start, goal, 0.77, r.actions), (Points{start, goal}));
}

TEST(RlssBestEffortAStar, GoesAroundAWallWithRotateForwardRunsOnTheRobotsGrid) {
  SearchWorld w;
  w.wall(2.0, -3.0, 3.0);
  const Vector3 start(0.13, 0.07, 1.0);
  const Vector3 goal(5.0, 0.0, 1.0);
  const SearchResult r =
      w.astar.search(w.freeSpace(start), start, goal, 0.77, 20000, core::StopCondition());
  ASSERT_EQ(r.status, SearchStatus::kReachedGoal);
  expectLemma3Form(r.actions);
  EXPECT_EQ(r.actions.front().type, SearchActionType::kRotate);
  EXPECT_EQ(r.actions.back().type, SearchActionType::kReachGoal);
  EXPECT_NEAR(planCost(start, goal, 0.77, r.actions), r.cost, 1e-9);
  const Points e = extractSegments(start, goal, 0.77, r.actions);
  ASSERT_GE(e.size(), 3U);
  EXPECT_EQ(e.front(), start);
  EXPECT_EQ(e.back(), goal);
  const SearchGrid grid{start, 0.77};
  for (std::size_t i = 0; i + 1 < e.size(); ++i) {
    EXPECT_TRUE(w.free.segmentFree(e[i], e[i + 1])) << "segment " << i;
    if (i + 1 < e.size() - 1) {
      EXPECT_LT((grid.center(grid.cellOf(e[i + 1])) - e[i + 1]).norm(), 1e-9)
          << "endpoint off the grid";
    }
  }
}

TEST(RlssBestEffortAStar, TreatsOtherRobotsAsObstacles) {
  SearchWorld w;
  const Vector3 start(0, 0, 1);
  const Vector3 goal(4, 0, 1);
  w.robots.push_back(AlignedBox::fromCenterSize(Vector3(2, 0, 1), Vector3(0.4, 3.0, 6.0)));
  const SearchResult r =
      w.astar.search(w.freeSpace(start), start, goal, 0.77, 20000, core::StopCondition());
  ASSERT_EQ(r.status, SearchStatus::kReachedGoal);
  EXPECT_GT(r.actions.size(), 1U);
  const Points e = extractSegments(start, goal, 0.77, r.actions);
  for (std::size_t i = 0; i + 1 < e.size(); ++i) {
    EXPECT_FALSE(sweptBoxIntersects(kShape, e[i], e[i + 1], w.robots[0]));
  }
}

TEST(RlssBestEffortAStar, ReturnsThePathToTheClosestStateWhenTheGoalIsEnclosed) {
  SearchWorld w;
  w.workspace = AlignedBox(Vector3(-3, -3, 0), Vector3(6, 3, 2));
  const Vector3 goal(4.0, 0.0, 1.0);
  // A closed shell around the goal.
  const AlignedBox outer =
      AlignedBox::fromCenterSize(Vector3(4.0, 0.0, 1.0), Vector3(2.0, 2.0, 2.0));
  for (double x = outer.min().x(); x < outer.max().x() - 1e-9; x += 0.5) {
    for (double y = outer.min().y(); y < outer.max().y() - 1e-9; y += 0.5) {
      for (double z = 0.0; z < 2.0 - 1e-9; z += 0.5) {
        const bool interior = x > outer.min().x() && x < outer.max().x() - 0.5 &&
                              y > outer.min().y() && y < outer.max().y() - 0.5 && z > 0.0 &&
                              z < 1.5;
        if (!interior) {
          w.map.addBox(AlignedBox(Vector3(x, y, z), Vector3(x + 0.5, y + 0.5, z + 0.5)));
        }
      }
    }
  }
  const Vector3 start(-1.0, 0.0, 1.0);
  const SearchResult r =
      w.astar.search(w.freeSpace(start), start, goal, 0.5, 100000, core::StopCondition());
  EXPECT_EQ(r.status, SearchStatus::kBestEffort);
  EXPECT_FALSE(r.budget_spent);
  expectLemma3Form(r.actions);
  for (const SearchAction& a : r.actions) {
    EXPECT_NE(a.type, SearchActionType::kReachGoal);
  }
  // The best state is right in front of the shell's face at x = 3.
  EXPECT_LE((r.end - goal).norm(), 1.5 + 1e-9);
  EXPECT_LT(r.end.x(), 3.0);
}

TEST(RlssBestEffortAStar, StopsAtTheExpansionBudgetAndOnRequest) {
  SearchWorld w;
  w.wall(2.0, -9.5, 9.5);
  const Vector3 start(0, 0, 1);
  const Vector3 goal(5, 0, 1);
  const SearchResult small =
      w.astar.search(w.freeSpace(start), start, goal, 0.3, 50, core::StopCondition());
  EXPECT_EQ(small.status, SearchStatus::kBestEffort);
  EXPECT_TRUE(small.budget_spent);
  EXPECT_EQ(small.expansions, 50);
  expectLemma3Form(small.actions);
  const SearchResult stopped =
      w.astar.search(w.freeSpace(start), start, goal, 0.3, 50000,
                     core::StopCondition::after(std::chrono::nanoseconds(0)));
  EXPECT_EQ(stopped.status, SearchStatus::kStopped);
}

TEST(RlssBestEffortAStar, StartAtTheGoalNeedsNoAction) {
  SearchWorld w;
  const Vector3 start(1, 1, 1);
  const SearchResult r =
      w.astar.search(w.freeSpace(start), start, start, 0.77, 100, core::StopCondition());
  EXPECT_EQ(r.status, SearchStatus::kReachedGoal);
  EXPECT_TRUE(r.actions.empty());
  EXPECT_EQ(extractSegments(start, start, 0.77, r.actions), (Points{start}));
}

TEST(RlssSegments, CollapsesForwardRunsAndDropsATinyReachGoal) {
  const Vector3 p(0, 0, 1);
  const double s = 0.5;
  const int px = directionIndex(1, 0, 0);
  const int py = directionIndex(0, 1, 1);
  const std::vector<SearchAction> actions{
      {SearchActionType::kRotate, px},  {SearchActionType::kForward, px},
      {SearchActionType::kForward, px}, {SearchActionType::kRotate, py},
      {SearchActionType::kForward, py}, {SearchActionType::kReachGoal, py}};
  const Vector3 corner = p + Vector3(1.0, 0, 0);
  const Vector3 last = corner + Vector3(0, 0.5, 0.5);
  EXPECT_EQ(extractSegments(p, Vector3(3, 3, 3), s, actions),
            (Points{p, corner, last, Vector3(3, 3, 3)}));
  EXPECT_EQ(extractSegments(p, last + Vector3(0, 0, 1e-4), s, actions), (Points{p, corner, last}));
}

TEST(RlssSegments, SplitsLongSegmentsIntoEqualCollinearParts) {
  Points e{Vector3(0, 0, 0), Vector3(7, 0, 0), Vector3(7, 2, 0), Vector3(7, 2, 0.5)};
  splitLongSegments(e, 3.0);
  ASSERT_EQ(e.size(), 6U);  // 7 m -> 3 parts, 2 m and 0.5 m stay whole
  EXPECT_TRUE(e[1].isApprox(Vector3(7.0 / 3.0, 0, 0)));
  EXPECT_TRUE(e[2].isApprox(Vector3(14.0 / 3.0, 0, 0)));
  EXPECT_EQ(e[3], Vector3(7, 0, 0));
  EXPECT_EQ(e.back(), Vector3(7, 2, 0.5));
  Points exact{Vector3(0, 0, 0), Vector3(6, 0, 0)};
  splitLongSegments(exact, 3.0);
  EXPECT_EQ(exact.size(), 3U);
  Points untouched = e;
  splitLongSegments(untouched, 0.0);
  EXPECT_EQ(untouched, e);
}

TEST(RlssDurations, FollowAlgorithmTwo) {
  const Vector3 p(0, 0, 0);
  const Points e{p, Vector3(3, 0, 0), Vector3(3, 4, 0)};  // lengths 3 and 4
  // Desired duration longer than the minimum: distributed by length, first piece s.
  DiscretePath d = assignDurations(e, 14.0, 2.0, 0.11, true);
  ASSERT_EQ(d.endpoints.size(), 4U);
  EXPECT_EQ(d.endpoints[0], p);
  EXPECT_EQ(d.endpoints[1], p);
  EXPECT_EQ(d.durations, (std::vector<double>{0.11, 6.0, 8.0}));
  // Goal time in the past or too soon: total length / gamma_1.
  d = assignDurations(e, -3.0, 2.0, 0.11, true);
  EXPECT_NEAR(d.durations[1], 1.5, 1e-12);
  EXPECT_NEAR(d.durations[2], 2.0, 1e-12);
  d = assignDurations(e, 1.0, 2.0, 0.11, true);
  EXPECT_NEAR(d.durations[1] + d.durations[2], 3.5, 1e-12);
  // Without the prepend (ablation) the first real segment gets s.
  d = assignDurations(e, 14.0, 2.0, 0.11, false);
  ASSERT_EQ(d.endpoints.size(), 3U);
  EXPECT_DOUBLE_EQ(d.durations[0], 0.11);
  EXPECT_NEAR(d.durations[1], 8.0, 1e-12);
  // A single point becomes one zero-length piece of duration s either way.
  for (bool prepend : {true, false}) {
    d = assignDurations(Points{p}, 2.0, 2.0, 0.11, prepend);
    EXPECT_EQ(d.endpoints, (Points{p, p}));
    EXPECT_EQ(d.durations, (std::vector<double>{0.11}));
  }
}

TEST(RlssDurations, MinimumPieceDurationFloorsShortPiecesButNotTheFirst) {
  const Vector3 p(0, 0, 0);
  // 2 mm to the goal at 3.67 m/s: Alg. 2 alone gives a 0.54 ms piece.
  const Points e{p, Vector3(0.002, 0, 0)};
  DiscretePath d = assignDurations(e, -1.0, 3.67, 0.11, true);
  ASSERT_EQ(d.durations.size(), 2U);
  EXPECT_NEAR(d.durations[1], 0.002 / 3.67, 1e-15);
  d = assignDurations(e, -1.0, 3.67, 0.11, true, 0.05);
  EXPECT_EQ(d.durations, (std::vector<double>{0.11, 0.05}));
  // Pieces longer than the floor keep their Alg. 2 durations; only the short one is raised.
  const Points mixed{p, Vector3(3, 0, 0), Vector3(3, 0.01, 0)};
  d = assignDurations(mixed, -1.0, 2.0, 0.11, true, 0.05);
  ASSERT_EQ(d.durations.size(), 3U);
  EXPECT_DOUBLE_EQ(d.durations[0], 0.11);
  EXPECT_NEAR(d.durations[1], 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(d.durations[2], 0.05);
  // Without the prepend the first piece is s, not the floor.
  d = assignDurations(e, -1.0, 3.67, 0.2, false, 0.05);
  EXPECT_EQ(d.durations, (std::vector<double>{0.2}));
}

TEST(RlssDiscretePlanning, RunsSearchExtractionAndDurations) {
  SearchWorld w;
  w.wall(2.0, -2.0, 2.0);
  DiscretePlanningInput in;
  in.position = Vector3(0, 0, 1);
  in.goal = Vector3(5, 0, 1);
  in.goal_time = 5.0;
  in.time = 1.0;
  in.max_speed = 3.67;
  const RlssConfig config;
  const DiscretePlanningResult r =
      planDiscretePath(w.freeSpace(in.position), w.astar, in, config, core::StopCondition());
  ASSERT_EQ(r.search.status, SearchStatus::kReachedGoal);
  ASSERT_GE(r.path.endpoints.size(), 4U);
  EXPECT_EQ(r.path.endpoints[0], r.path.endpoints[1]);
  EXPECT_EQ(r.path.durations.front(), config.safety_duration);
  double total = 0.0;
  for (std::size_t i = 1; i < r.path.durations.size(); ++i) {
    total += r.path.durations[i];
  }
  EXPECT_NEAR(total, 4.0, 1e-9);
}

TEST(RlssDiscretePlanning, WidensTheBudgetOnceWhenTheSearchCannotLeaveThePosition) {
  // Right in front of a wall with the goal behind it: every state the small budget reaches is
  // farther from the goal than p, so the best-effort path is p itself.
  SearchWorld w;
  w.wall(1.0, -2.0, 2.0);  // voxel-aligned, 0.65 m ahead of the robot's face: no full step fits
  DiscretePlanningInput in;
  in.position = Vector3(0.25, 0, 1);
  in.goal = Vector3(5, 0, 1);
  in.goal_time = 5.0;
  in.time = 0.0;
  in.max_speed = 3.67;
  RlssConfig once;
  once.max_search_expansions = 100;
  once.stuck_search_factor = 1;
  const DiscretePlanningResult stuck =
      planDiscretePath(w.freeSpace(in.position), w.astar, in, once, core::StopCondition());
  ASSERT_EQ(stuck.search.status, SearchStatus::kBestEffort);
  ASSERT_TRUE(stuck.search.budget_spent) << stuck.search.expansions << " expansions, end " << stuck.search.end.transpose();
  EXPECT_LT((stuck.search.end - in.position).norm(), 1e-9);
  EXPECT_FALSE(stuck.widened);
  RlssConfig widen = once;
  widen.stuck_search_factor = 200;
  const DiscretePlanningResult r =
      planDiscretePath(w.freeSpace(in.position), w.astar, in, widen, core::StopCondition());
  EXPECT_TRUE(r.widened);
  EXPECT_EQ(r.search.status, SearchStatus::kReachedGoal);
  EXPECT_GT(r.search.expansions, once.max_search_expansions);
}


// Path hysteresis (DiscretePlanningInput::hysteresis): a wall across y in [-1, 1] at x = 2 between p
// and g leaves two routes of equal length, around y > 1 and around y < -1.
struct TwoRoutes {
  SearchWorld w;
  DiscretePlanningInput in;
  TwoRoutes() {
    w.wall(2.0, -1.0, 1.0);
    in.position = Vector3(0, 0, 1);
    in.goal = Vector3(5, 0, 1);
    in.goal_time = 5.0;
    in.max_speed = 3.67;
  }
  static RlssConfig withHysteresis() {
    RlssConfig c;
    c.path_hysteresis = 0.1;
    return c;
  }
  DiscretePlanningResult plan(const Points* previous, const RlssConfig& config = withHysteresis()) {
    in.previous_route = previous;
    in.hysteresis = config.path_hysteresis;  // what RlssPlanner passes while not stalled
    return planDiscretePath(w.freeSpace(in.position), w.astar, in, config, core::StopCondition());
  }
};

bool passesSide(const Points& route, double sign) {
  return std::any_of(route.begin(), route.end(),
                     [sign](const Vector3& e) { return sign * e.y() > 1.0; });
}

/// The route mirrored across y = 0, with its inner vertices' y scaled by `stretch`.
Points mirrored(const Points& route, double stretch = 1.0) {
  Points out = route;
  for (std::size_t i = 1; i + 1 < out.size(); ++i) {
    out[i].y() *= -stretch;
  }
  return out;
}

TEST(RlssPathHysteresis, KeepsThePreviousRouteWhenItIsNotMuchLonger) {
  TwoRoutes t;
  const DiscretePlanningResult fresh = t.plan(nullptr);
  ASSERT_EQ(fresh.search.status, SearchStatus::kReachedGoal);
  EXPECT_FALSE(fresh.reused);
  ASSERT_EQ(fresh.route.front(), t.in.position);
  // Whichever side the search picks, the mirror route on the other side is kept.
  const double side = passesSide(fresh.route, 1.0) ? 1.0 : -1.0;
  ASSERT_TRUE(passesSide(fresh.route, side));
  const Points other = mirrored(fresh.route);
  const DiscretePlanningResult kept = t.plan(&other);
  EXPECT_TRUE(kept.reused);
  EXPECT_TRUE(passesSide(kept.route, -side));
  EXPECT_EQ(kept.route.front(), t.in.position);
  EXPECT_EQ(kept.route.back(), t.in.goal);
  EXPECT_EQ(kept.path.endpoints.front(), kept.path.endpoints[1]);  // prepend still applies
  // Off: the search's route.
  const RlssConfig off;  // default: off
  EXPECT_DOUBLE_EQ(off.path_hysteresis, 0.0);
  const DiscretePlanningResult plain = t.plan(&other, off);
  EXPECT_FALSE(plain.reused);
  EXPECT_EQ(plain.route, fresh.route);
}

TEST(RlssPathHysteresis, DropsThePreviousRouteWhenBlockedOrTooLong) {
  TwoRoutes t;
  const DiscretePlanningResult fresh = t.plan(nullptr);
  ASSERT_GE(fresh.route.size(), 3U);
  const Points other = mirrored(fresh.route);
  ASSERT_TRUE(t.plan(&other).reused);
  // A detour twice as far out is more than 10 % longer.
  const Points far = mirrored(fresh.route, 2.0);
  EXPECT_FALSE(t.plan(&far).reused);
  // A robot in the middle of the mirror route's longest segment blocks it.
  std::size_t longest = 1;
  for (std::size_t i = 1; i < other.size(); ++i) {
    if ((other[i] - other[i - 1]).norm() > (other[longest] - other[longest - 1]).norm()) {
      longest = i;
    }
  }
  const Vector3 blocker = 0.5 * (other[longest] + other[longest - 1]);
  t.w.robots.push_back(AlignedBox::fromCenterSize(blocker, Vector3::Constant(0.2)));
  EXPECT_FALSE(t.plan(&other).reused);
}

TEST(RlssPathHysteresis, EntersAtTheRobotsPlaceAlongTheRouteAndFollowsAMovedGoal) {
  SearchWorld w;
  const Points previous{Vector3(0, 0, 1), Vector3(0, 2, 1), Vector3(4, 2, 1), Vector3(4, 0, 1)};
  // The robot is on the second segment: the route is entered at its end (4, 2), not at (0, 2)
  // and without a shortcut to (4, 0).
  const Vector3 p(1, 2.1, 1);
  Points route = reuseRoute(w.freeSpace(p), p, previous, previous.back(), 0.385);
  EXPECT_EQ(route, (Points{p, Vector3(4, 2, 1), Vector3(4, 0, 1)}));
  // Right at the end of that segment the next vertex is the entry.
  const Vector3 q(3.9, 2, 1);
  route = reuseRoute(w.freeSpace(q), q, previous, previous.back(), 0.385);
  EXPECT_EQ(route, (Points{q, Vector3(4, 0, 1)}));
  // A goal that moved on is joined from the first vertex in free sight of it.
  const Vector3 moved(4, -3, 1);
  route = reuseRoute(w.freeSpace(p), p, previous, moved, 0.385);
  EXPECT_EQ(route, (Points{p, Vector3(4, 2, 1), moved}));
  // Nothing to reuse.
  EXPECT_TRUE(reuseRoute(w.freeSpace(p), p, Points{p}, moved, 0.385).empty());
}

}  // namespace
}  // namespace mrnav::planning::rlss
