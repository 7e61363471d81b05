// report::latency: publication -> recorder latency per topic and the control loop's odometry ->
// motor command latency (docs/stack.md, "Latency from odometry to motor command").
#include "report/recording_report.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace {

using nlohmann::json;

json sample(const std::string& topic, std::uint32_t robot, std::uint64_t seq, double stamp, double wall) {
  json s{{"header", {{"robot", robot}, {"seq", seq}, {"stamp_s", stamp}, {"frame", "world"}, {"time_source", "sim"}}}};
  if (topic == "mrnav/odometry") {
    s["position"] = {0.0, 0.0, 1.0};
  } else {
    s["speeds_radps"] = {453.0, 453.0, 453.0, 453.0};
  }
  return json{{"topic", topic}, {"recv_wall_s", wall}, {"recv_sim_s", stamp}, {"sample", s}};
}

std::string writeLines(const std::string& name, const std::vector<json>& lines) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream out(path);
  for (const json& l : lines) {
    out << l.dump() << "\n";
  }
  return path;
}

json trace(const std::string& topic, std::uint32_t robot, std::uint64_t seq, double wall) {
  return json{{"topic", topic}, {"robot", robot}, {"seq", seq}, {"wall_s", wall}};
}

TEST(ReportLatency, PairsEachMotorCommandWithTheLatestPublicationOfItsOdometryStamp) {
  const std::string odom = "mrnav/odometry";
  const std::string motor = "mrnav/motor_speeds";
  // The world republishes the start state (stamp 0) before the run starts: seq 1 and 2.
  const std::string recording = writeLines("latency_recording.jsonl", {
      sample(odom, 0, 1, 0.0, 100.0005), sample(odom, 0, 2, 0.0, 101.0005), sample(odom, 0, 3, 0.01, 101.0105),
      sample(motor, 0, 1, 0.0, 101.003), sample(motor, 0, 2, 0.01, 101.013),
      sample(odom, 1, 1, 0.0, 101.0005), sample(motor, 1, 1, 0.0, 101.004),
      // A command whose odometry publication is not in the traces is not paired.
      sample(motor, 1, 2, 0.02, 101.03)});
  const std::string world = writeLines("latency_world.jsonl", {
      trace(odom, 0, 1, 100.0), trace(odom, 0, 2, 101.0), trace(odom, 0, 3, 101.01), trace(odom, 1, 1, 101.0)});
  const std::string controllers = writeLines("latency_controllers.jsonl", {
      trace(motor, 0, 1, 101.002), trace(motor, 0, 2, 101.0125), trace(motor, 1, 1, 101.0035),
      trace(motor, 1, 2, 101.025)});

  const json out = mrnav::report::latency(mrnav::report::readRecording(recording), {world, controllers});
  const json& control = out.at("odometry_to_motor_speeds");
  EXPECT_EQ(control.at("motor_commands").get<int>(), 4);
  ASSERT_EQ(control.at("count").get<int>(), 3);  // 2 ms, 2.5 ms, 3.5 ms
  EXPECT_NEAR(control.at("max_ms").get<double>(), 3.5, 1e-6);
  EXPECT_NEAR(control.at("mean_ms").get<double>(), (2.0 + 2.5 + 3.5) / 3.0, 1e-6);
  // Publication -> recorder receipt of odometry: 0.5 ms for every sample.
  const json& odometry = out.at(odom);
  EXPECT_EQ(odometry.at("published").get<int>(), 4);
  EXPECT_EQ(odometry.at("delivered").get<int>(), 4);
  EXPECT_NEAR(odometry.at("max_ms").get<double>(), 0.5, 1e-6);
  EXPECT_FALSE(out.contains(motor));  // motor commands are not a recorder-latency topic
}

TEST(ReportLatency, NoMotorCommandsNoControlEntry) {
  const std::string recording =
      writeLines("latency_kinematic.jsonl", {sample("mrnav/odometry", 0, 1, 0.0, 100.001)});
  const std::string world = writeLines("latency_kinematic_world.jsonl", {trace("mrnav/odometry", 0, 1, 100.0)});
  const json out = mrnav::report::latency(mrnav::report::readRecording(recording), {world});
  EXPECT_FALSE(out.contains("odometry_to_motor_speeds"));
  EXPECT_EQ(out.at("mrnav/odometry").at("delivered").get<int>(), 1);
}

}  // namespace
