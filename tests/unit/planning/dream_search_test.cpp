/// DREAM's goal selection (Sec. 6.3.2), sweep collision checks and discrete search (Sec. 6.3.3).

#include "planner_conformance.hpp"
#include "dream_test_support.hpp"

#include "planning/dream/discrete_search.hpp"
#include "planning/dream/goal_selection.hpp"
#include "planning/dream/sweep_collision.hpp"
#include "prediction/behavior_models.hpp"

#include <gtest/gtest.h>

#include <random>
#include <unordered_map>

namespace mrnav::planning::dream {
namespace {

using geometry::AlignedBox;

const AlignedBox kShape = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));

SearchInput baseInput(const Vector3& start, const Vector3& goal) {
  SearchInput in;
  in.start = start;
  in.goal = goal;
  in.shape = kShape;
  in.positions = AlignedBox(Vector3(-20, -20, 0.1), Vector3(20, 20, 5.9));
  in.max_speed = 5.0;
  in.forward_speeds = {2.0, 3.5, 4.5};
  in.forward_durations = {0.5, 0.5, 0.5};
  in.horizon = std::max(2.0, 1.5 * (goal - start).norm() / in.max_speed);
  return in;
}

/// A wall of boxes in the plane x in [x0, x0 + 0.5] spanning y in [-w, w], z in [0, 6].
void addWall(map::ObstacleMap& map, double x0, double half_width, double probability) {
  map.addBox(AlignedBox(Vector3(x0, -half_width, 0.0), Vector3(x0 + 0.5, half_width, 6.0)),
             probability);
}

/// True when the robot shape swept along the path meets a box of `map`.
bool pathHits(const std::vector<PathState>& path, const map::ObstacleMap& map) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    for (const map::ObstacleBox& o : map.boxes()) {
      if (sweepsIntersect(kShape, path[i].p, path[i + 1].p, o.box, Vector3::Zero(), Vector3::Zero())) {
        return true;
      }
    }
  }
  return false;
}

TEST(DreamGoalSelection, ClosestPointPlusHorizonSkipsLikelyObstacles) {
  const splines::PiecewiseBezier d =
      testing::straightLine(Vector3(0, 0, 1), Vector3(10, 0, 1), 1.0);  // 10 s, 1 m/s
  std::vector<map::ObstacleBox> scratch;
  // Robot near d(3): T~ = 3, goal at T~ + tau = 5.5 without obstacles.
  GoalSelection g = selectGoal(d, kShape, nullptr, Vector3(3.0, 0.4, 1.0), 2.5, 0.1, 0.01, scratch);
  EXPECT_NEAR(g.closest_time, 3.0, 1e-9);
  EXPECT_NEAR(g.goal_time, 5.5, 1e-9);
  EXPECT_TRUE(g.goal.isApprox(Vector3(5.5, 0, 1)));
  // A likely obstacle over d(5.5 .. 6.5) moves the goal past it; an unlikely one does not.
  map::ObstacleMap map(0.5);
  map.addBox(AlignedBox(Vector3(5.0, -0.5, 0.5), Vector3(6.5, 0.5, 1.5)), 0.9);
  g = selectGoal(d, kShape, &map, Vector3(3.0, 0.4, 1.0), 2.5, 0.95, 0.01, scratch);
  EXPECT_NEAR(g.goal_time, 5.5, 1e-9) << "0.9 < p_min = 0.95 is ignored";
  g = selectGoal(d, kShape, &map, Vector3(3.0, 0.4, 1.0), 2.5, 0.1, 0.01, scratch);
  EXPECT_GT(g.goal_time, 6.6 - 1e-9);
  EXPECT_LT(g.goal_time, 6.62);
  EXPECT_TRUE(g.free);
  // Near the end the horizon is clamped to T.
  g = selectGoal(d, kShape, nullptr, Vector3(9.5, 0, 1), 2.5, 0.1, 0.01, scratch);
  EXPECT_NEAR(g.goal_time, 10.0, 1e-9);
}

TEST(DreamSweepCollision, MatchesTimeFreeGeometry) {
  const AlignedBox unit = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(1.0));
  // Crossing sweeps (an X) intersect although the boxes never meet at the same time.
  EXPECT_TRUE(sweepsIntersect(unit, Vector3(-5, 0, 0), Vector3(5, 0, 0), unit, Vector3(0, -5, 0),
                              Vector3(0, 5, 0)));
  // Parallel sweeps 1.2 m apart miss; 0.9 m apart meet; exactly 1 m apart touch (closed).
  EXPECT_FALSE(sweepsIntersect(unit, Vector3(0, 0, 0), Vector3(5, 0, 0), unit, Vector3(0, 2.2, 0),
                               Vector3(5, 1.2, 0)));
  EXPECT_TRUE(sweepsIntersect(unit, Vector3(0, 0, 0), Vector3(5, 0, 0), unit, Vector3(0, 0.9, 0),
                              Vector3(5, 0.9, 0)));
  EXPECT_TRUE(sweepsIntersect(unit, Vector3(0, 0, 0), Vector3(5, 0, 0), unit, Vector3(0, 1.0, 0),
                              Vector3(5, 1.0, 0)));
  // A diagonal segment passing beside a box corner: the AABBs overlap, the sweeps do not.
  const AlignedBox corner(Vector3(0.9, 0.9, -1), Vector3(2, 2, 1));
  EXPECT_FALSE(sweepsIntersect(kShape, Vector3(0, 1.5, 0), Vector3(1.5, 0, 0), corner,
                               Vector3::Zero(), Vector3::Zero()));
  EXPECT_TRUE(sweepsIntersect(kShape, Vector3(0, 2.5, 0), Vector3(2.5, 0, 0), corner,
                              Vector3::Zero(), Vector3::Zero()));
  // Agrees with dense sampling of both sweeps on random pairs.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Vector3 a0(u(rng), u(rng), u(rng)), a1(u(rng), u(rng), u(rng));
    const Vector3 b0(u(rng), u(rng), u(rng)), b1(u(rng), u(rng), u(rng));
    const AlignedBox sa = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3(0.3, 0.5, 0.4));
    const AlignedBox sb = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3(0.6, 0.2, 0.3));
    bool sampled = false;
    for (int i = 0; i <= 60 && !sampled; ++i) {
      for (int j = 0; j <= 60 && !sampled; ++j) {
        sampled = sa.translated(a0 + (a1 - a0) * (i / 60.0))
                      .intersects(sb.translated(b0 + (b1 - b0) * (j / 60.0)));
      }
    }
    if (sampled) {
      EXPECT_TRUE(sweepsIntersect(sa, a0, a1, sb, b0, b1)) << trial;
    }
    const bool exact = sweepsIntersect(sa, a0, a1, sb, b0, b1);
    if (!exact) {
      EXPECT_FALSE(sampled) << trial;
    }
  }
}

TEST(DreamSearch, StraightLineWhenFree) {
  DreamSearch search;
  const SearchInput in = baseInput(Vector3(0, 0, 2), Vector3(6, 0, 2));
  const SearchResult r = search.search(in, core::StopCondition());
  ASSERT_EQ(r.status, SearchStatus::kOptimal);
  ASSERT_EQ(r.path.size(), 2U);
  EXPECT_EQ(r.path.back().action, Action::kReachGoal);
  EXPECT_TRUE(r.path.back().p.isApprox(in.goal));
  EXPECT_NEAR(r.path.back().t, in.horizon, 1e-12);
  EXPECT_NEAR(r.path.back().cost[kDistance], 6.0, 1e-12);
}

TEST(DreamSearch, PrefersAvoidingLikelyObstacles) {
  // A wall across the straight line: a likely one is flown around, at a longer distance.
  map::ObstacleMap likely(0.5);
  addWall(likely, 3.0, 1.0, 0.95);
  SearchInput in = baseInput(Vector3(0, 0, 2), Vector3(7, 0, 2));
  in.obstacles = &likely;
  in.max_expansions = 20000;
  DreamSearch search;
  SearchResult r = search.search(in, core::StopCondition());
  ASSERT_EQ(r.status, SearchStatus::kOptimal);
  EXPECT_FALSE(pathHits(r.path, likely));
  EXPECT_EQ(r.path.back().static_probability, 0.0);
  EXPECT_GT(r.path.back().cost[kDistance], 7.0 + 0.1);
  for (const PathState& s : r.path) {
    EXPECT_TRUE(s.colliding.empty());
  }

  // When every route crosses the wall, the search cannot prove optimality (every collision-free
  // state has a lower f) and returns its best effort; the probabilities follow Sec. 6.3.3.1.
  map::ObstacleMap two(0.5);
  two.addBox(AlignedBox(Vector3(3.0, -20, 0.0), Vector3(3.5, 20, 6.0)), 0.6);   // unavoidable
  SearchInput closed = baseInput(Vector3(0, 0, 2), Vector3(7, 0, 2));
  closed.obstacles = &two;
  closed.max_expansions = 2000;
  r = search.search(closed, core::StopCondition());
  ASSERT_EQ(r.status, SearchStatus::kBestEffort);
  ASSERT_GE(r.path.size(), 2U);
  const PathState& last = r.path.back();
  ASSERT_FALSE(last.colliding.empty());
  // Crossing the 0.5 m wall meets a few of its voxels, each with p = 0.6 (stored as float
  // log-odds by the octree, hence the tolerance).
  const double expected = 1.0 - std::pow(0.4, static_cast<double>(last.colliding.size()));
  EXPECT_NEAR(last.static_probability, expected, 1e-6);
  EXPECT_GT(last.cost[kStatic], 0.0);
}

TEST(DreamSearch, CollisionProbabilityOfStaticObstaclesIsCountedOnce) {
  // The start already overlaps an obstacle: p(not C_s(x1)) = 1 - p, and passing it again does
  // not count it twice.
  map::ObstacleMap map(0.5);
  map.addBox(AlignedBox(Vector3(0.0, 0.0, 2.0), Vector3(0.5, 0.5, 2.5)), 0.7);
  SearchInput in = baseInput(Vector3(0.25, 0.25, 2.25), Vector3(4, 0.25, 2.25));
  in.obstacles = &map;
  in.max_expansions = 2000;
  DreamSearch search;
  const SearchResult r = search.search(in, core::StopCondition());
  ASSERT_GE(r.path.size(), 2U);
  EXPECT_NEAR(r.path.front().static_probability, 0.7, 1e-6);
  EXPECT_NEAR(r.path.back().static_probability, 0.7, 1e-6);
  EXPECT_EQ(r.path.back().colliding.size(), 1U);
}

using test_support::movingObstacle;

TEST(DreamSearch, AvoidsAMovingObstacleUnderConstantVelocity) {
  // An obstacle crossing the straight line from the side: the straight path meets its sweep,
  // so the search leaves the line and keeps every behaviour model alive.
  std::vector<DynamicObstacle> dynamic{movingObstacle(Vector3(4, -4, 2), Vector3(0, 2, 0))};
  SearchInput in = baseInput(Vector3(0, 0, 2), Vector3(8, 0, 2));
  in.dynamic = &dynamic;
  DreamSearch search;
  const SearchResult r = search.search(in, core::StopCondition());
  ASSERT_EQ(r.status, SearchStatus::kOptimal);
  ASSERT_GE(r.path.size(), 3U);
  EXPECT_EQ(r.path.back().dynamic_probability, 0.0);
  for (const PathState& s : r.path) {
    ASSERT_EQ(s.surviving.size(), 1U);
  }
  // The model's positions follow the constant velocity over the path's times.
  for (const PathState& s : r.path) {
    EXPECT_TRUE(s.surviving[0].position.isApprox(Vector3(4, -4, 2) + Vector3(0, 2, 0) * s.t, 1e-9));
  }
  // With the obstacle parked on the line for good, the collision probability is its mass.
  std::vector<DynamicObstacle> blocking{movingObstacle(Vector3(8, 0, 2), Vector3::Zero(), 0.5)};
  in.dynamic = &blocking;
  in.max_expansions = 2000;
  const SearchResult b = search.search(in, core::StopCondition());
  ASSERT_GE(b.path.size(), 2U);
  EXPECT_NEAR(b.path.back().dynamic_probability, 1.0, 1e-12)
      << "the only model of the obstacle collides: the conditional is 0 / 0.5";
}

TEST(DreamSearch, RespectsADshtPlaneAndCutsItsCostAtTTeam) {
  // A teammate plane x <= 3 (ego side): the goal at x = 6 violates it. Before T_team the
  // violation costs, after it it does not.
  std::vector<TeammateConstraint> planes{
      TeammateConstraint{RobotId{2}, geometry::Hyperplane(Vector3::UnitX(), -3.0)}};
  SearchInput in = baseInput(Vector3(0, 0, 2), Vector3(6, 0, 2));
  in.teammates = &planes;
  in.teammate_horizon = 1.0;
  in.max_expansions = 20000;
  DreamSearch search;
  SearchResult r = search.search(in, core::StopCondition());
  ASSERT_GE(r.path.size(), 2U);
  // The plane is crossed only after T_team, so its cost is 0: every state before T_team is on
  // the ego side.
  EXPECT_EQ(r.path.back().cost[kTeam], 0.0);
  for (const PathState& s : r.path) {
    if (s.t <= 1.0) {
      EXPECT_LE(s.p.x() + 0.1, 3.0 + 1e-9) << "t=" << s.t;
      EXPECT_TRUE(s.violated.empty());
    }
  }
  EXPECT_EQ(r.path.back().violated, std::vector<int>{0});
  // With T_team beyond the horizon the violation costs; the path still ends at the goal.
  in.teammate_horizon = 100.0;
  r = search.search(in, core::StopCondition());
  ASSERT_GE(r.path.size(), 2U);
  EXPECT_GT(r.path.back().cost[kTeam], 0.0);
}

TEST(DreamSearch, TheConstraintStrategyDiscardsMovesAcrossADshtPlane) {
  // Sec. 6.4.2.12: with teammate_hard_constraints a move that crosses a DSHT plane before
  // T_team is no state. A plane with the goal beyond it leaves no goal path: the Cost strategy
  // returns one through it, the Constraint strategy the path to the closest state before it.
  // A plane the goal satisfies is gone round, every state respecting it.
  std::vector<TeammateConstraint> wall{
      TeammateConstraint{RobotId{2}, geometry::Hyperplane(Vector3::UnitX(), -3.0)}};
  SearchInput in = baseInput(Vector3(0, 0, 2), Vector3(6, 0, 2));
  in.teammates = &wall;
  in.teammate_horizon = 100.0;
  in.max_expansions = 5000;
  DreamSearch search;
  const SearchResult cost = search.search(in, core::StopCondition());
  ASSERT_GE(cost.path.size(), 2U);
  EXPECT_GT(cost.path.back().cost[kTeam], 0.0);
  in.teammate_hard_constraints = true;
  const SearchResult hard = search.search(in, core::StopCondition());
  EXPECT_EQ(hard.status, SearchStatus::kBestEffort);
  ASSERT_GE(hard.path.size(), 2U);
  for (const PathState& s : hard.path) {  // up to the plane, never across it
    EXPECT_LE(s.p.x() + 0.1, 3.0 + 1e-9) << "t=" << s.t;
    EXPECT_TRUE(s.violated.empty());
  }
  EXPECT_GT(hard.path.back().p.x(), 1.5);  // as close to the goal as the plane allows

  // A plane the goal satisfies: the path goes round it and every state respects it.
  std::vector<TeammateConstraint> side{TeammateConstraint{
      RobotId{2}, geometry::Hyperplane(Vector3(1, -1, 0).normalized(), -1.0)}};
  in.teammates = &side;
  in.goal = Vector3(3, 6, 2);
  const SearchResult around = search.search(in, core::StopCondition());
  ASSERT_GE(around.path.size(), 2U);
  EXPECT_TRUE(around.path.back().p.isApprox(in.goal));
  for (const PathState& s : around.path) {
    EXPECT_TRUE(s.violated.empty()) << "t=" << s.t;
    EXPECT_EQ(s.cost[kTeam], 0.0);
  }

  // A start beyond the plane: the inherited violation is no reason to discard, only new ones.
  in.start = Vector3(4, 0, 2);
  in.teammates = &wall;
  in.goal = Vector3(6, 0, 2);
  const SearchResult inherited = search.search(in, core::StopCondition());
  ASSERT_GE(inherited.path.size(), 2U);
  EXPECT_TRUE(inherited.path.back().p.isApprox(in.goal));
}

TEST(DreamSearch, TimeLimitedBestEffort) {
  // A goal behind a long wall of certain obstacles: an expired budget after the first
  // expansion still returns a goal path (the start's REACHGOAL), flagged best effort.
  map::ObstacleMap map(0.5);
  addWall(map, 3.0, 8.0, 1.0);
  SearchInput in = baseInput(Vector3(0, 0, 2), Vector3(7, 0, 2));
  in.obstacles = &map;
  in.max_expansions = 1;
  DreamSearch search;
  SearchResult r = search.search(in, core::StopCondition());
  EXPECT_EQ(r.status, SearchStatus::kBestEffort);
  ASSERT_EQ(r.path.size(), 2U);
  EXPECT_TRUE(r.path.back().p.isApprox(in.goal));
  // More budget: a better (lower cost) goal path.
  in.max_expansions = 3000;
  const SearchResult more = search.search(in, core::StopCondition());
  ASSERT_GE(more.path.size(), 2U);
  EXPECT_TRUE(lexicographicLess(more.path.back().cost, r.path.back().cost));
  // Stopped before the first expansion: nothing to return.
  in.max_expansions = 0;
  const SearchResult none =
      search.search(in, core::StopCondition::after(std::chrono::nanoseconds(0)));
  EXPECT_EQ(none.status, SearchStatus::kStopped);
  EXPECT_TRUE(none.path.empty());
}

TEST(DreamSearch, LexicographicOrder) {
  const CostVector a{0, 0, 0, 5, 1, 0};
  const CostVector b{0, 0, 0, 4, 9, 9};
  const CostVector c{1e-6, 0, 0, 0, 0, 0};
  EXPECT_TRUE(lexicographicLess(b, a));
  EXPECT_TRUE(lexicographicLess(a, c));
  const CostVector noise{1e-13, 0, 0, 4, 9, 9};
  EXPECT_FALSE(lexicographicLess(b, noise)) << "below kCostResolution the distance decides";
  EXPECT_TRUE(lexicographicLess(noise, a));
}

TEST(DreamSearch, OrderKeyGivesTheLexicographicOrder) {
  // Probability terms near and below kCostResolution, equal and unequal distances.
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> pick(0, 4);
  const std::array<double, 5> probability{0.0, 1e-13, 4e-10, 6e-10, 0.25};
  const std::array<double, 5> other{0.0, 1.0, 1.0 + 1e-12, 2.5, 3.0};
  for (int trial = 0; trial < 20000; ++trial) {
    CostVector a{};
    CostVector b{};
    for (std::size_t i = 0; i < 6; ++i) {
      const auto& values = i <= kTeam ? probability : other;
      a[i] = values[static_cast<std::size_t>(pick(rng))];
      b[i] = values[static_cast<std::size_t>(pick(rng))];
    }
    ASSERT_EQ(lexicographicLess(a, b), orderKey(a) < orderKey(b)) << trial;
  }
}

TEST(DreamSearch, StateIndexMatchesAHashMapAcrossGrowthAndClear) {
  StateIndex index;
  std::unordered_map<std::uint64_t, int> reference;
  std::mt19937_64 rng(11);
  // Few distinct keys, so that lookups of present keys and overwrites are frequent.
  std::uniform_int_distribution<std::uint64_t> key(0, 5000);
  for (int round = 0; round < 3; ++round) {
    for (int i = 0; i < 20000; ++i) {
      const std::uint64_t k = key(rng) * 0x100000001b3ULL;
      bool inserted = false;
      int& stored = index.findOrInsert(k, i, inserted);
      const auto [it, fresh] = reference.try_emplace(k, i);
      ASSERT_EQ(inserted, fresh);
      ASSERT_EQ(stored, it->second);
      if (i % 3 == 0) {
        stored = i + 1000000;  // overwrite through the returned reference
        it->second = stored;
      }
      ASSERT_EQ(index.find(k), it->second);
    }
    ASSERT_EQ(index.size(), reference.size());
    ASSERT_LE(2 * index.size(), index.capacity());
    for (const auto& [k, v] : reference) {
      ASSERT_EQ(index.find(k), v);
    }
    EXPECT_EQ(index.find(5001 * 0x100000001b3ULL), -1);
    const std::size_t capacity = index.capacity();
    index.clear();
    reference.clear();
    EXPECT_EQ(index.size(), 0U);
    EXPECT_EQ(index.capacity(), capacity) << "clear keeps the capacity";
    EXPECT_EQ(index.find(0), -1);
  }
}

TEST(DreamSearch, ReusedSearchGivesTheSameResult) {
  // The arenas and the state index are kept between calls: a search after another, larger one
  // returns what a fresh search returns (moving obstacles, so D and the desired velocities of
  // the expansions matter).
  std::vector<DynamicObstacle> dynamic{movingObstacle(Vector3(4, -4, 2), Vector3(0, 2, 0)),
                                       movingObstacle(Vector3(6, 3, 2), Vector3(0, -1, 0), 0.5)};
  map::ObstacleMap map(0.5);
  addWall(map, 3.0, 1.0, 0.7);
  SearchInput in = baseInput(Vector3(0, 0, 2), Vector3(9, 0, 2));
  in.dynamic = &dynamic;
  in.obstacles = &map;
  in.max_expansions = 400;
  DreamSearch fresh;
  const SearchResult expected = fresh.search(in, core::StopCondition());
  DreamSearch reused;
  SearchInput big = in;
  big.goal = Vector3(-12, 8, 3);
  big.max_expansions = 3000;
  (void)reused.search(big, core::StopCondition());
  const SearchResult again = reused.search(in, core::StopCondition());
  ASSERT_EQ(again.path.size(), expected.path.size());
  EXPECT_EQ(again.status, expected.status);
  EXPECT_EQ(again.expansions, expected.expansions);
  EXPECT_EQ(again.generated, expected.generated);
  EXPECT_EQ(again.reopened, expected.reopened);
  for (std::size_t i = 0; i < again.path.size(); ++i) {
    EXPECT_EQ(again.path[i].p, expected.path[i].p) << i;
    EXPECT_EQ(again.path[i].t, expected.path[i].t) << i;
    EXPECT_EQ(again.path[i].cost, expected.path[i].cost) << i;
    EXPECT_EQ(again.path[i].colliding, expected.path[i].colliding) << i;
    ASSERT_EQ(again.path[i].surviving.size(), expected.path[i].surviving.size()) << i;
  }
}

TEST(DreamSearch, RunArenaKeepsRunsContiguousAndStable) {
  RunArena arena;
  arena.clear(10);
  ASSERT_EQ(arena.blockEntries(), 16U) << "the block size is rounded up to a power of two";
  const auto entry = [](int model) { return ModelPosition{model, Vector3(model, -model, 0.5 * model)}; };
  struct Run {
    std::size_t begin;
    int first;
    int length;
  };
  std::vector<Run> runs;
  int next = 0;
  for (int length : {4, 4, 3, 0, 7, 16, 1, 9, 15, 2}) {
    const std::size_t begin = arena.beginRun(static_cast<std::size_t>(length));
    EXPECT_LE(begin % 16 + static_cast<std::size_t>(length), 16U) << "a run never crosses a block";
    for (int i = 0; i < length; ++i) {
      arena.push(entry(next + i));
    }
    EXPECT_EQ(arena.size(), begin + static_cast<std::size_t>(length));
    runs.push_back(Run{begin, next, length});
    next += length;
  }
  // Earlier runs are untouched by later growth.
  for (const Run& r : runs) {
    for (int i = 0; i < r.length; ++i) {
      const ModelPosition& e = arena[r.begin + static_cast<std::size_t>(i)];
      EXPECT_EQ(e.model, r.first + i);
      EXPECT_EQ(e.position, entry(r.first + i).position);
    }
  }
  // Truncation rewinds; the next run reuses the space.
  const std::size_t blocks = arena.blockCount();
  arena.truncate(runs[4].first);
  EXPECT_EQ(arena.beginRun(5), runs[4].first);
  arena.push(entry(100));
  EXPECT_EQ(arena[runs[4].first].model, 100);
  EXPECT_EQ(arena.blockCount(), blocks);
  // clear keeps the blocks for the same block size.
  arena.clear(10);
  EXPECT_EQ(arena.size(), 0U);
  EXPECT_EQ(arena.blockCount(), blocks);
  arena.clear(20);
  EXPECT_EQ(arena.blockCount(), 0U) << "a new block size drops the old blocks";
  EXPECT_EQ(arena.blockEntries(), 32U);
}

}  // namespace
}  // namespace mrnav::planning::dream
