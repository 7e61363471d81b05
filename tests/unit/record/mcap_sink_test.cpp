#include "record/sinks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "recording/mcap_recovery.hpp"
#include "scenario/scenario.hpp"

namespace mrnav::record {
namespace {

using nlohmann::json;

scenario::Scenario kinematic8() {
  return scenario::loadScenarioFile(std::string(MRNAV_SOURCE_DIR) + "/deploy/scenarios/stack/kinematic_8.yaml",
                                    {"stack"});
}

json header(double t, std::uint32_t robot) {
  return json{{"stamp_s", t}, {"time_source", "sim"}, {"robot", robot}, {"frame", "world"}, {"seq", 0}};
}

/// Clock and robot 0's odometry at t = from, from + 0.05, ... < to.
void feed(RecordingSink& sink, int from, int to) {
  for (int k = from; k < to; ++k) {
    const double t = 0.05 * k;
    sink.sample("mrnav/clock", 0.0, t, json{{"header", header(t, 0)}, {"wall_time_s", t}, {"real_time_factor", 1.0}});
    sink.sample("mrnav/odometry", 0.0, t,
                json{{"header", header(t, 0)}, {"position", json::array({0.01 * k, 0.0, 2.5})}});
  }
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Read {
  std::vector<double> odometry_s;    // log times of mrnav/odometry
  std::vector<double> frames_s;      // log times of /mrnav/scene
  std::vector<json> recorder;        // mrnav/recorder payloads
  std::size_t static_scenes{0};
};

Read read(const std::string& path) {
  Read r;
  const recording::McapScan scan = recording::scanMcap(
      path, [&](const recording::McapDataSection& data, std::uint16_t channel, recording::McapTime t,
                recording::McapTime, std::string_view payload) {
        const std::string& topic = data.channels.at(channel).topic;
        const double s = static_cast<double>(t) * 1e-9;
        if (topic == "mrnav/odometry") {
          r.odometry_s.push_back(s);
        } else if (topic == "/mrnav/scene") {
          r.frames_s.push_back(s);
        } else if (topic == "/mrnav/scene/static") {
          ++r.static_scenes;
        } else if (topic == "mrnav/recorder") {
          r.recorder.push_back(json::parse(payload));
        }
      });
  EXPECT_TRUE(scan.complete);
  return r;
}

TEST(McapSink, ARestartedRecorderContinuesTheKilledOnesFile) {
  const scenario::Scenario scenario = kinematic8();
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "sink_restart.mcap";
  std::string killed;
  {
    auto first = makeMcapSink(dir + "sink_live.mcap", "", scenario, 0);
    feed(*first, 0, 40);  // t < 2 s
    first->flush();
    const std::string flushed = readFile(dir + "sink_live.mcap");
    feed(*first, 40, 60);  // t < 3 s: in the file after the next flush, then torn
    first->flush();
    const std::string later = readFile(dir + "sink_live.mcap");
    ASSERT_GT(later.size(), flushed.size());
    killed = later.substr(0, flushed.size() + (later.size() - flushed.size()) / 2);
  }  // (the live sink closes its own file; the copy is what a SIGKILL would have left)
  std::ofstream(path, std::ios::binary | std::ios::trunc) << killed;
  const std::string scene_json = dir + "sink_restart_scene.json";
  {
    auto restarted = makeMcapSink(path, scene_json, scenario, 0, true);
    feed(*restarted, 70, 100);  // the recorder was down for t in [3, 3.5) s
    restarted->finish(0.0, json{{"mrnav/clock", {{"accepted", 30}}}});
  }
  const Read r = read(path);
  // Every odometry sample of the first flush (t < 2 s), none twice, then the restarted
  // recorder's; the torn second chunk is gone.
  ASSERT_EQ(r.odometry_s.size(), 40U + 30U);
  for (std::size_t i = 1; i < r.odometry_s.size(); ++i) {
    EXPECT_LT(r.odometry_s[i - 1], r.odometry_s[i]) << i;
  }
  EXPECT_NEAR(r.odometry_s[39], 0.05 * 39, 1e-9);
  EXPECT_NEAR(r.odometry_s[40], 0.05 * 70, 1e-9);
  // The restart marker at the last kept sample's time, then the statistics.
  ASSERT_EQ(r.recorder.size(), 2U);
  const json& marker = r.recorder[0];
  ASSERT_TRUE(marker.contains("restart")) << marker.dump();
  EXPECT_NEAR(marker["recv_sim_s"].get<double>(), 0.05 * 39, 1e-9);
  EXPECT_GT(marker["restart"]["dropped_bytes"].get<std::uint64_t>(), 0U);
  const auto frames_kept = static_cast<std::uint64_t>(
      std::count_if(r.frames_s.begin(), r.frames_s.end(), [](double t) { return t <= 0.05 * 39 + 1e-9; }));
  EXPECT_EQ(frames_kept, 20U) << "frames 0, 0.1, ..., 1.9 s";
  EXPECT_EQ(marker["restart"]["messages_kept"].get<std::uint64_t>(), 40U + 40U + frames_kept + 1U)
      << "clocks, odometry, frames and the static scene of the killed recorder";
  EXPECT_TRUE(r.recorder[1].contains("mrnav/clock"));
  // Scene frames: one per replanning period from t = 0, none repeated by the restart.
  ASSERT_FALSE(r.frames_s.empty());
  for (std::size_t i = 1; i < r.frames_s.size(); ++i) {
    EXPECT_LT(r.frames_s[i - 1], r.frames_s[i]) << i;
  }
  EXPECT_NEAR(r.frames_s.front(), 0.0, 1e-9);
  EXPECT_EQ(r.static_scenes, 1U) << "the killed recorder's static scene, not repeated";
  // The replay page's scene holds the frames from before the restart too.
  const json scene = json::parse(readFile(scene_json));
  EXPECT_EQ(scene.at("frames").at("t").size(), r.frames_s.size());
}

TEST(McapSink, AFileThatIsNotMcapIsNotContinued) {
  const std::string path = ::testing::TempDir() + "sink_not_mcap.mcap";
  std::ofstream(path, std::ios::binary | std::ios::trunc) << "{\"topic\": \"mrnav/clock\"}\n";
  EXPECT_THROW((void)makeMcapSink(path, "", kinematic8(), 0, true), recording::McapFormatError);
  EXPECT_EQ(readFile(path), "{\"topic\": \"mrnav/clock\"}\n");
}

}  // namespace
}  // namespace mrnav::record
