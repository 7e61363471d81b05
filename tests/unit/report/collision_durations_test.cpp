// report::contactIntervals / unionLength and readRecording's handling of restarts: the world's
// collision begin/end events give contact durations (the dynamic obstacles' only source), a
// restarted recorder's marker and a resumed world's repeated odometry (docs/faults.md).
#include "report/recording_report.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <string>
#include <vector>

namespace mrnav::report {
namespace {

using nlohmann::json;

TEST(ContactIntervals, PairsBeginsWithEndsPerRobotAndKind) {
  const std::vector<RecordedCollision> events{
      {1, "dynamic_obstacle", 2.0, false}, {0, "teammate", 1.0, false},    {1, "dynamic_obstacle", 2.5, true},
      {0, "teammate", 1.2, true},          {1, "dynamic_obstacle", 4.0, false},  // still open at the end
      {1, "dynamic_obstacle", 4.5, false},                                        // repeated begin: no new one
      {0, "static_obstacle", 3.0, true}};                                         // end without a begin
  const std::vector<ContactInterval> c = contactIntervals(events, 6.0);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].robot, 0u);
  EXPECT_EQ(c[0].kind, "teammate");
  EXPECT_DOUBLE_EQ(c[0].end_s - c[0].start_s, 0.2);
  EXPECT_EQ(c[1].kind, "dynamic_obstacle");
  EXPECT_DOUBLE_EQ(c[1].start_s, 2.0);
  EXPECT_DOUBLE_EQ(c[1].end_s, 2.5);
  EXPECT_DOUBLE_EQ(c[2].start_s, 4.0);
  EXPECT_DOUBLE_EQ(c[2].end_s, 6.0);
}

TEST(ContactIntervals, UnionLengthMergesOverlaps) {
  EXPECT_DOUBLE_EQ(unionLength({}), 0.0);
  EXPECT_DOUBLE_EQ(unionLength({{1.0, 2.0}, {1.5, 3.0}, {4.0, 4.5}}), 2.5);
  EXPECT_DOUBLE_EQ(unionLength({{4.0, 4.5}, {1.0, 2.0}, {1.2, 1.3}}), 1.5);
}

json line(const std::string& topic, double sim, const json& sample) {
  return json{{"topic", topic}, {"recv_wall_s", 100.0 + sim}, {"recv_sim_s", sim}, {"sample", sample}};
}

json header(std::uint32_t robot, double stamp, std::uint64_t seq) {
  return json{{"robot", robot}, {"seq", seq}, {"stamp_s", stamp}, {"frame", "world"}, {"time_source", "sim"}};
}

json odometry(double stamp, double x, std::uint64_t seq) {
  return line("mrnav/odometry", stamp, json{{"header", header(0, stamp, seq)}, {"position", {x, 0.0, 1.0}}});
}

TEST(ReadRecording, CountsRecorderRestartsAndLetsAResumedWorldReplaceItsRepeatedOdometry) {
  const std::string path = ::testing::TempDir() + "restarted_recording.jsonl";
  {
    std::ofstream out(path);
    out << odometry(1.0, 1.0, 1).dump() << "\n" << odometry(1.1, 1.1, 2).dump() << "\n";
    out << odometry(1.2, 1.2, 3).dump() << "\n";
    out << R"({"topic": "mrnav/odometry", "recv_wal)" << "\n";  // cut by a SIGKILL, closed on append
    out << json{{"topic", "mrnav/recorder"}, {"recv_wall_s", 102.0}, {"recv_sim_s", 1.2},
                {"restart", {{"appended_at_byte", 300}, {"cut_line", true}}}}
               .dump()
        << "\n";
    // The world resumed from its checkpoint at 1.1 s and moved differently from there.
    out << odometry(1.1, 1.05, 1).dump() << "\n" << odometry(1.2, 1.1, 2).dump() << "\n";
    out << line("mrnav/collision_events", 1.2,
                json{{"header", header(0, 1.2, 1)}, {"kind", "dynamic_obstacle"}, {"ended", false}})
               .dump()
        << "\n";
    out << line("mrnav/collision_events", 1.5,
                json{{"header", header(0, 1.5, 2)}, {"kind", "dynamic_obstacle"}, {"ended", true}})
               .dump()
        << "\n";
    out << json{{"topic", "mrnav/recorder"}, {"recv_wall_s", 103.0}, {"statistics", json::object()}}.dump() << "\n";
  }
  const Recording r = readRecording(path);
  EXPECT_EQ(r.recorder_restarts, 1u);
  EXPECT_EQ(r.malformed_lines, 1u);
  EXPECT_TRUE(r.recorder_statistics.is_object());
  EXPECT_EQ(r.odometry_superseded, 2u);
  ASSERT_EQ(r.odometry.at(0).size(), 3u);
  EXPECT_DOUBLE_EQ(r.odometry.at(0)[1].second.x(), 1.05);
  EXPECT_DOUBLE_EQ(r.odometry.at(0)[2].second.x(), 1.1);
  ASSERT_EQ(r.collisions.size(), 2u);
  const std::vector<ContactInterval> c = contactIntervals(r.collisions, 3.0);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].end_s - c[0].start_s, 0.3, 1e-12);
}

}  // namespace
}  // namespace mrnav::report
