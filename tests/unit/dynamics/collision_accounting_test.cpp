#include <gtest/gtest.h>

#include <vector>

#include "map/obstacle_map.hpp"
#include "metrics/metrics.hpp"

namespace mrnav::metrics {
namespace {

using geometry::AlignedBox;

/// Robot 0 moves along x through a static box ([1, 2] in x), robot 1 along y through a dynamic
/// obstacle, robot 2 sits where robot 0 passes later (teammates); 0.01 s samples.
TEST(CollisionEpisodes, CountedByKindWithStartAndEndTimes) {
  map::ObstacleMap m(0.5);
  m.addBox(AlignedBox(Vector3(1.0, -0.5, 0.0), Vector3(2.0, 0.5, 2.0)), 1.0);
  const AlignedBox cube = AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));
  MetricsRecorder recorder({RobotBody{cube, Vector3(10, 0, 1)}, RobotBody{cube, Vector3(0, 20, 1)},
                            RobotBody{cube, Vector3(4.005, 0, 1)}},
                           &m, scenario::MetricsConfig{});
  const AlignedBox dynamic_obstacle(Vector3(-10.5, 4.0, 0.0), Vector3(-9.5, 5.0, 2.0));
  for (int k = 0; k <= 600; ++k) {
    const double t = 0.01 * k;
    const Points positions{Vector3(t, 0, 1), Vector3(-10, t, 1), Vector3(4.005, 0, 1)};
    recorder.record(t, positions, {dynamic_obstacle});
  }
  const std::vector<CollisionEpisode>& e = recorder.episodes();
  // In start order: static (robot 0), teammate (robots 0 and 2), dynamic (robot 1).
  ASSERT_EQ(e.size(), 4u);
  // Static: robot 0's box [x-0.1, x+0.1] overlaps [1, 2] (open sets) for 0.9 < x < 2.1.
  EXPECT_EQ(e[0].robot, 0u);
  EXPECT_EQ(e[0].kind, CollisionKind::kStaticObstacle);
  EXPECT_NEAR(e[0].start_s, 0.91, 1e-9);
  EXPECT_NEAR(e[0].end_s, 2.10, 1e-9);
  // Teammates 0 and 2 overlap for 3.805 < x < 4.205: one episode per robot.
  for (std::size_t i : {1u, 2u}) {
    EXPECT_EQ(e[i].kind, CollisionKind::kTeammate);
    EXPECT_NEAR(e[i].start_s, 3.81, 1e-9);
    EXPECT_NEAR(e[i].end_s, 4.21, 1e-9);
  }
  EXPECT_EQ(e[1].robot, 0u);
  EXPECT_EQ(e[2].robot, 2u);
  // Dynamic: robot 1 overlaps [4, 5] in y for 3.9 < y < 5.1.
  EXPECT_EQ(e[3].robot, 1u);
  EXPECT_EQ(e[3].kind, CollisionKind::kDynamicObstacle);
  EXPECT_NEAR(e[3].start_s, 3.91, 1e-9);
  EXPECT_NEAR(e[3].end_s, 5.10, 1e-9);
  EXPECT_FALSE(e[3].ongoing());
  const std::vector<RobotOutcome> out = recorder.outcomes();
  EXPECT_TRUE(out[0].static_collision && !out[0].dynamic_collision);
  EXPECT_TRUE(out[1].dynamic_collision && !out[1].static_collision);
  EXPECT_NEAR(out[1].dynamic_collision_duration_s, 1.19, 1e-9);
}

}  // namespace
}  // namespace mrnav::metrics
