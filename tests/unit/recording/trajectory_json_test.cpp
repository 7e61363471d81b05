#include "recording/trajectory_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mrnav::recording {
namespace {

using nlohmann::json;

splines::PiecewiseBezier twoPieces() {
  return splines::PiecewiseBezier(
      {splines::Bezier(Points{Vector3(0.1, 0.2, 1.0 / 3.0), Vector3(1, 2, 3),
                              Vector3(std::sqrt(2.0), -1e-17, 7)},
                       0.7),
       splines::Bezier(Points{Vector3(std::sqrt(2.0), -1e-17, 7), Vector3(5, 5, 5)}, 1.0 / 7.0)});
}

TEST(TrajectoryJson, TextRoundTripIsExact) {
  const splines::PiecewiseBezier t = twoPieces();
  const json j = json::parse(trajectoryToJson(t).dump());
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0].at("degree").get<int>(), 2);
  const splines::PiecewiseBezier back = trajectoryFromJson(j);
  ASSERT_EQ(back.pieces().size(), t.pieces().size());
  for (std::size_t i = 0; i < t.pieces().size(); ++i) {
    EXPECT_EQ(back.pieces()[i].duration(), t.pieces()[i].duration());
    EXPECT_EQ(back.pieces()[i].controlPoints(), t.pieces()[i].controlPoints());
  }
  EXPECT_EQ(vectorFromJson(json::parse(vectorToJson(Vector3(1.0 / 3.0, 1e300, -0.0)).dump())),
            Vector3(1.0 / 3.0, 1e300, -0.0));
}

TEST(TrajectoryJson, RejectsMalformedTrajectoriesNamingTheField) {
  const json good = trajectoryToJson(twoPieces());
  auto expectRejected = [](const json& j, const std::string& needle) {
    try {
      (void)trajectoryFromJson(j, "plan");
      ADD_FAILURE() << "accepted " << j.dump();
    } catch (const JsonFormatError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectRejected(json::array(), "plan: empty trajectory");
  expectRejected(json::object(), "plan: expected an array");
  json bad = good;
  bad[1]["duration"] = nullptr;  // what a NaN becomes in JSON
  expectRejected(bad, "plan[1].duration");
  bad = good;
  bad[0]["duration"] = -1.0;
  expectRejected(bad, "plan[0].duration");
  bad = good;
  bad[0]["control_points"][1] = json::array({1, 2});
  expectRejected(bad, "plan[0].control_points[1]");
  bad = good;
  bad[0]["control_points"] = json::array();
  expectRejected(bad, "plan[0].control_points");
  bad = good;
  bad[0]["degree"] = 5;
  expectRejected(bad, "plan[0].degree");
  bad = good;
  bad[1].erase("control_points");
  expectRejected(bad, "plan[1]");
  EXPECT_THROW((void)vectorFromJson(json::array({1.0, "x", 2.0})), JsonFormatError);
  EXPECT_THROW((void)vectorFromJson(json(3.0)), JsonFormatError);
}

TEST(TrajectoryJson, DegreeIsOptional) {
  json j = trajectoryToJson(twoPieces());
  j[0].erase("degree");
  EXPECT_EQ(trajectoryFromJson(j).pieces()[0].degree(), 2);
}

}  // namespace
}  // namespace mrnav::recording
