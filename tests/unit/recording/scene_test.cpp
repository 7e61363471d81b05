#include "recording/scene.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>

#include "test_output.hpp"

namespace mrnav::recording {
namespace {

using nlohmann::json;

splines::PiecewiseBezier line(const Vector3& a, const Vector3& b, double duration) {
  return splines::PiecewiseBezier({splines::Bezier(Points{a, b}, duration)});
}

SceneSetup twoRobots() {
  SceneSetup s;
  s.source = "lab";
  s.name = "test";
  s.workspace = geometry::AlignedBox(Vector3(-2, -2, 0), Vector3(2, 2, 2));
  s.obstacles.emplace_back(Vector3(0.5, 0.5, 0), Vector3(1, 1, 2));
  const auto shape = geometry::AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(0.2));
  s.robots.push_back(SceneRobotSetup{0, shape, Vector3(-1, 0, 1), Vector3(1, 0, 1)});
  s.robots.push_back(SceneRobotSetup{1, shape, Vector3(1, 0, 1), Vector3(-1, 0, 1)});
  return s;
}

SceneFrame frameAt(double t, RobotDisplayState s0, RobotDisplayState s1) {
  SceneFrame f;
  f.t = t;
  f.positions = {Vector3(-1 + t, 0, 1), Vector3(1 - t, 0, 1)};
  f.states = {s0, s1};
  f.plans = {Points{f.positions[0], Vector3(1, 0, 1)}, Points{}};
  return f;
}

const json* entityById(const json& update, const std::string& id) {
  for (const json& e : update.at("entities")) {
    if (e.at("id") == id) {
      return &e;
    }
  }
  return nullptr;
}

TEST(Scene, PlansAreSampledToTheirEnd) {
  const auto p = samplePlan(line(Vector3::Zero(), Vector3(1, 0, 0), 1.0), 2.0, 0.3);
  ASSERT_EQ(p.points.size(), 5U) << "ceil(1 / 0.3) = 4 intervals";
  EXPECT_DOUBLE_EQ(p.t0, 2.0);
  EXPECT_DOUBLE_EQ(p.dt, 0.25);
  EXPECT_TRUE(p.points.back().isApprox(Vector3(1, 0, 0)));
  const auto capped = samplePlan(line(Vector3::Zero(), Vector3(1, 0, 0), 10.0), 0.0, 0.1, 8);
  EXPECT_EQ(capped.points.size(), 8U);
  EXPECT_TRUE(samplePlan(splines::PiecewiseBezier(), 0.0).points.empty());
  EXPECT_THROW((void)samplePlan(splines::PiecewiseBezier(), 0.0, 0.0), std::invalid_argument);
}

TEST(Scene, ActivePartOfAPlanStartsAtTheFrameTime) {
  const auto p = samplePlan(line(Vector3::Zero(), Vector3(1, 0, 0), 1.0), 2.0, 0.25);
  const Points from = p.from(2.6);
  ASSERT_EQ(from.size(), 3U);  // the point at 2.6, then 2.75 and 3.0
  EXPECT_TRUE(from.front().isApprox(Vector3(0.6, 0, 0)));
  EXPECT_EQ(p.from(1.0).size(), 5U) << "before the start: the whole plan";
  EXPECT_TRUE(p.from(3.5).empty()) << "after the end";
}

TEST(Scene, FrameUpdateDrawsRobotsPlansAndCollisions) {
  const SceneSetup setup = twoRobots();
  const json u = frameSceneUpdate(setup, frameAt(0.9, RobotDisplayState::kColliding, RobotDisplayState::kMoving));
  const json* robot = entityById(u, "robot/0");
  ASSERT_NE(robot, nullptr);
  EXPECT_EQ(robot->at("frame_id"), "world");
  EXPECT_EQ(robot->at("timestamp").at("nsec"), 900000000);
  EXPECT_EQ(robot->at("cubes").size(), 1U);
  EXPECT_DOUBLE_EQ(robot->at("cubes")[0].at("pose").at("position").at("x").get<double>(), -0.1);
  EXPECT_DOUBLE_EQ(robot->at("cubes")[0].at("color").at("r").get<double>(), 0.9) << "red: colliding";
  EXPECT_EQ(robot->at("metadata")[0].at("value"), "colliding");
  EXPECT_EQ(entityById(u, "plan/0")->at("lines").size(), 1U);
  EXPECT_EQ(entityById(u, "plan/1")->at("lines").size(), 0U) << "no plan: empty entity";
  EXPECT_EQ(entityById(u, "collisions")->at("spheres").size(), 1U);
  EXPECT_EQ(entityById(u, "planes/0"), nullptr) << "no planes without has_planes";
  SceneFrame bad = frameAt(1.0, RobotDisplayState::kMoving, RobotDisplayState::kMoving);
  bad.states.pop_back();
  EXPECT_THROW((void)frameSceneUpdate(setup, bad), std::invalid_argument);
}

TEST(Scene, PlanesArePatchesOnThePlane) {
  const SceneSetup setup = twoRobots();
  SceneFrame f = frameAt(0.5, RobotDisplayState::kMoving, RobotDisplayState::kMoving);
  f.has_planes = true;
  f.planes.push_back(ScenePlane{0, 1, geometry::Hyperplane(Vector3::UnitX(), 0.0)});  // x <= 0
  const json u = frameSceneUpdate(setup, f);
  const json* planes = entityById(u, "planes/0");
  ASSERT_NE(planes, nullptr);
  ASSERT_EQ(planes->at("triangles").size(), 1U);
  for (const json& p : planes->at("triangles")[0].at("points")) {
    EXPECT_NEAR(p.at("x").get<double>(), 0.0, 1e-9) << "every corner lies on x = 0";
  }
  EXPECT_EQ(entityById(u, "planes/1")->at("triangles").size(), 0U);
}

TEST(Scene, StaticUpdateHasObstaclesGoalsAndWorkspace) {
  const json u = staticSceneUpdate(twoRobots(), 0.0);
  EXPECT_EQ(entityById(u, "obstacles")->at("cubes").size(), 1U);
  EXPECT_EQ(entityById(u, "goals")->at("spheres").size(), 2U);
  EXPECT_EQ(entityById(u, "workspace")->at("lines")[0].at("points").size(), 24U) << "12 edges";
}

TEST(Scene, SchemaDescribesSceneUpdate) {
  const json schema = json::parse(sceneUpdateJsonSchema());
  EXPECT_EQ(schema.at("title"), "foxglove.SceneUpdate");
  const json& entity = schema.at("properties").at("entities").at("items").at("properties");
  for (const char* key : {"timestamp", "frame_id", "id", "lifetime", "frame_locked", "metadata",
                          "arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts",
                          "models"}) {
    EXPECT_TRUE(entity.contains(key)) << key;
  }
}

TEST(Scene, RecordingWritesTheMcapAndTheViewerJson) {
  const std::string path = test::outputPath("scene.mcap");
  std::ofstream file(path, std::ios::binary);
  McapWriter mcap(file, McapWriterOptions{"", "test", 512});
  SceneRecording rec(twoRobots(), &mcap);
  rec.addPlan(0, samplePlan(line(Vector3(-1, 0, 1), Vector3(1, 0, 1), 2.0), 0.0));
  rec.addFailure(1, 0.1, "infeasible", "no solution");
  for (int k = 0; k <= 20; ++k) {
    rec.addFrame(frameAt(0.1 * k, RobotDisplayState::kMoving, RobotDisplayState::kPlanFailed));
  }
  EXPECT_THROW(rec.addFrame(frameAt(1.0, RobotDisplayState::kMoving, RobotDisplayState::kMoving)),
               std::invalid_argument)
      << "time must increase";
  EXPECT_THROW(rec.addPlan(5, TimedPolyline{}), std::invalid_argument);
  mcap.close();
  file.close();
  EXPECT_EQ(rec.frames(), 21U);
  const json v = rec.viewerJson();
  EXPECT_EQ(v.at("format"), "mrnav-scene");
  EXPECT_EQ(v.at("frames").at("t").size(), 21U);
  EXPECT_EQ(v.at("frames").at("positions")[20].size(), 6U);
  EXPECT_EQ(v.at("frames").at("states")[3][1], 3);
  EXPECT_EQ(v.at("plans")[0].size(), 1U);
  EXPECT_EQ(v.at("plans")[1].size(), 0U);
  EXPECT_EQ(v.at("failures")[0].at("status"), "infeasible");
  EXPECT_EQ(v.at("obstacles")[0].size(), 6U);
  EXPECT_EQ(v.at("states").size(), 5U);
  const std::string json_path = test::outputPath("scene.json");
  rec.writeViewerJson(json_path);
  test::writeExpectation(path, "--scene-json " + json_path);
  EXPECT_THROW(rec.writeViewerJson("/nonexistent-dir/scene.json"), std::runtime_error);
}

}  // namespace
}  // namespace mrnav::recording
