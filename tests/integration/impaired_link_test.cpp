// The impaired transport on real Fast DDS traffic: the link model's statistics, what DDS QoS
// classes make of a lossy link, discovery impairment, and the simulation clock.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>

#include "dds/link_measurement.hpp"
#include "dds/reader.hpp"
#include "dds/sim_clock.hpp"
#include "dds/topics.hpp"
#include "dds/writer.hpp"
#include "dds_test_support.hpp"

namespace mrnav::dds {
namespace {

using namespace testing;
using Probe = msgs::LinkProbe;

std::int64_t wallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// Sends `n` probes round-robin over `writers` writers every `interval` and collects arrivals
/// until `drain` after the last send.
std::vector<ProbeArrival> probe(const Participant& sender, const Participant& receiver,
                                const std::string& name, std::uint64_t n, std::size_t writers,
                                std::chrono::microseconds interval,
                                std::chrono::milliseconds drain) {
  const std::string topic = uniqueTopic(name);
  ReaderOptions ro;
  ro.queue_capacity = n + 16;
  Reader<Probe> reader(receiver, topic, qos::kProbeReader, {}, ro);
  std::vector<std::unique_ptr<Writer<Probe>>> ws;
  for (std::size_t i = 0; i < writers; ++i) {
    ws.push_back(std::make_unique<Writer<Probe>>(sender, topic, qos::kProbeWriter));
  }
  EXPECT_TRUE(reader.waitForMatched(static_cast<std::int32_t>(writers), 30s));
  for (const auto& w : ws) {
    EXPECT_TRUE(w->waitForMatched(1, 30s));
  }
  std::vector<ProbeArrival> arrivals;
  auto collect = [&] {
    const std::int64_t now = wallNs();
    for (const Probe& p : reader.take()) {
      arrivals.push_back({p.seq(), static_cast<double>(now - p.send_wall_time_ns()) * 1e-9});
    }
  };
  const auto start = std::chrono::steady_clock::now();
  Probe p;
  for (std::uint64_t i = 0; i < n; ++i) {
    std::this_thread::sleep_until(start + interval * static_cast<std::int64_t>(i));
    p.seq(i);
    p.writer_index(static_cast<std::uint32_t>(i % writers));
    p.send_wall_time_ns(wallNs());
    ws[i % writers]->writeMessage(p);
    collect();
  }
  const auto end = std::chrono::steady_clock::now() + drain;
  while (std::chrono::steady_clock::now() < end && arrivals.size() < n) {
    reader.waitForData(5ms);
    collect();
  }
  return arrivals;
}

class ImpairedLink : public ::testing::Test {
 protected:
  void SetUp() override {
    loadProfiles();
    disableIntraprocessDelivery();
  }
};

TEST_F(ImpairedLink, TransportDropsAndDelaysAsConfigured) {
  const Participant sender(qos::kLinkLossyFast, options("impaired_sender", 1));
  const Participant receiver(qos::kLinkLossyFast, options("impaired_receiver", 2));
  ASSERT_TRUE(sender.impaired());
  const double kappa = sender.link()->drop_probability;
  const double delta = sender.link()->delay_mean_s;
  constexpr std::uint64_t kN = 800;
  constexpr std::size_t kWriters = 16;
  const auto interval =
      std::chrono::microseconds(static_cast<std::int64_t>(6.0 * delta / kWriters * 1e6));
  const auto arrivals = probe(sender, receiver, "impaired_model", kN, kWriters, interval, 1000ms);

  // What the transport did (every user message decided once).
  const LinkStatistics t = sender.linkStatistics();
  ASSERT_GE(t.datagrams, kN);
  const double n = static_cast<double>(t.datagrams);
  EXPECT_NEAR(static_cast<double>(t.dropped) / n, kappa, 5.0 * std::sqrt(kappa * (1 - kappa) / n));
  ASSERT_GT(t.delayed, 0u);
  EXPECT_NEAR(t.delay_sum_s / static_cast<double>(t.delayed), delta,
              5.0 * delta / std::sqrt(static_cast<double>(t.delayed)));
  EXPECT_GT(t.passed_discovery, 0u) << "discovery is exempt by default";
  EXPECT_EQ(t.overflow, 0u);

  // What the application saw.
  const LinkMeasurement m = summarize(kN, arrivals);
  const LinkExpectation e = expectMeasurement(
      kappa, delta, kN, m.received, std::chrono::duration<double>(interval).count() * kWriters);
  const auto failures = checkMeasurement(m, e, 5.0, 0.005, true);
  EXPECT_TRUE(failures.empty()) << ::testing::PrintToString(failures);
  EXPECT_EQ(m.duplicates, 0u);
}

TEST_F(ImpairedLink, BestEffortReaderDiscardsProbesOvertakenOnTheSameWriter) {
  // One writer, probes 1 ms apart, delays ~ Exp(20 ms): most probes are overtaken by a later
  // one of the same writer and a best-effort reader drops them (it keeps only newer sequence
  // numbers); DDS never shows re-ordering within one writer (docs/links.md).
  const Participant sender(qos::kLinkLossyFast, options("overtake_sender", 3));
  const Participant receiver(qos::kLinkLossyFast, options("overtake_receiver", 4));
  const auto arrivals = probe(sender, receiver, "overtake", 300, 1, 1000us, 500ms);
  const LinkMeasurement m = summarize(300, arrivals);
  EXPECT_GT(m.drop_rate, 0.25 + 0.2);
  EXPECT_EQ(m.reordered, 0u);
}

TEST_F(ImpairedLink, ReliableTrajectoriesSurviveTheLossyLink) {
  const Participant sender(qos::kLinkLossyFast, options("reliable_sender", 5));
  const Participant receiver(qos::kLinkLossyFast, options("reliable_receiver", 6));
  ValidationContext context;
  context.robots = RobotRegistry::firstN(10);
  const std::string topic = uniqueTopic("reliable_trajectories");
  Reader<msgs::Trajectory> reader(receiver, topic, qos::kTrajectoryReader, context);
  Writer<msgs::Trajectory> writer(sender, topic, qos::kTrajectoryWriter);
  ASSERT_TRUE(writer.waitForMatched(1, 30s));
  ASSERT_TRUE(reader.waitForMatched(1, 30s));
  TrajectorySample traj;
  traj.trajectory =
      splines::PiecewiseBezier({splines::Bezier(Points{Vector3(0, 0, 1), Vector3(1, 1, 1)}, 1.0)});
  for (std::uint32_t robot = 0; robot < 10; ++robot) {
    traj.header.robot_id = RobotId{robot};
    traj.plan_id = robot;
    ASSERT_TRUE(writer.write(traj));
  }
  std::set<std::uint32_t> robots;
  ASSERT_TRUE(eventually(
      [&] {
        reader.waitForData(20ms);
        for (const auto& s : reader.take()) {
          robots.insert(s.header.robot_id.value);
        }
        return robots.size() == 10;
      },
      30000ms))
      << robots.size() << " of 10 trajectories arrived";
  EXPECT_GT(sender.linkStatistics().dropped + receiver.linkStatistics().dropped, 0u);
}

TEST_F(ImpairedLink, ImpairedDiscoveryStillMatches) {
  const std::string pid = std::to_string(::getpid());
  const std::string profile = "impaired_discovery_" + pid;
  const auto path = std::filesystem::temp_directory_path() / ("mrnav_it_" + pid + ".xml");
  std::ofstream(path)
      << R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <transport_descriptors><transport_descriptor>
    <transport_id>udp_)"
      << pid << R"(</transport_id><type>UDPv4</type><maxInitialPeersRange>32</maxInitialPeersRange>
  </transport_descriptor></transport_descriptors>
  <participant profile_name=")"
      << profile << R"("><rtps>
    <builtin><initialPeersList><locator><udpv4><address>127.0.0.1</address></udpv4></locator></initialPeersList></builtin>
    <userTransports><transport_id>udp_)"
      << pid << R"(</transport_id></userTransports>
    <useBuiltinTransports>false</useBuiltinTransports>
    <propertiesPolicy><properties>
      <property><name>mrnav.link.drop_probability</name><value>0.25</value></property>
      <property><name>mrnav.link.delay_mean_s</name><value>0.01</value></property>
      <property><name>mrnav.link.seed</name><value>3</value></property>
      <property><name>mrnav.link.impair_discovery</name><value>true</value></property>
    </properties></propertiesPolicy>
  </rtps></participant>
</profiles></dds>)";
  loadProfileFile(path.string());
  std::filesystem::remove(path);
  const Participant sender(profile, options("discovery_sender", 7));
  const Participant receiver(profile, options("discovery_receiver", 8));
  ASSERT_TRUE(sender.link()->impair_discovery);
  const std::string topic = uniqueTopic("impaired_discovery");
  Reader<msgs::PlanningSignal> reader(receiver, topic, qos::kSignalReader);
  Writer<msgs::PlanningSignal> writer(sender, topic, qos::kSignalWriter);
  ASSERT_TRUE(writer.waitForMatched(1, 60s));
  ASSERT_TRUE(reader.waitForMatched(1, 60s));
  PlanningSignalSample sig;
  sig.header.robot_id = RobotId{1};
  sig.header.frame_id = frames::kNone;
  sig.planning_start_s = 4.0;
  ASSERT_TRUE(writer.write(sig));
  std::vector<PlanningSignalSample> got;
  ASSERT_TRUE(eventually([&] {
    reader.waitForData(20ms);
    for (auto& s : reader.take()) {
      got.push_back(std::move(s));
    }
    return !got.empty();
  }));
  EXPECT_DOUBLE_EQ(got.front().planning_start_s, 4.0);
  const LinkStatistics t = sender.linkStatistics();
  EXPECT_EQ(t.passed_discovery, 0u);
  EXPECT_GT(t.dropped, 0u);
}

TEST_F(ImpairedLink, CleanProfileInstallsNoImpairment) {
  const Participant clean(qos::kLinkCleanUdp, options("clean_link"));
  EXPECT_FALSE(clean.impaired());
  const LinkStatistics t = clean.linkStatistics();
  EXPECT_EQ(t.datagrams + t.passed_discovery + t.dropped, 0u);
}

TEST_F(ImpairedLink, SimClockFollowsTheWorldClockTopic) {
  const Participant world(qos::kLinkCleanUdp, options("clock_world"));
  const Participant service(qos::kLinkCleanUdp, options("clock_service"));
  const std::string topic = uniqueTopic("clock");
  SimClock clock(service, topic);
  Writer<msgs::Clock> ticks(world, topic, qos::kStateWriter);
  ASSERT_TRUE(ticks.waitForMatched(1, 20s));
  EXPECT_FALSE(clock.synchronized());
  EXPECT_DOUBLE_EQ(clock.now(), 0.0);
  std::thread publisher([&] {
    ClockSample tick;
    for (int i = 1; i <= 300; ++i) {
      tick.header.stamp_s = 0.01 * i;
      tick.real_time_factor = 2.0;
      ticks.write(tick);
      std::this_thread::sleep_for(5ms);
    }
  });
  EXPECT_TRUE(clock.waitUntil(1.0, 20s));
  EXPECT_GE(clock.now(), 1.0);
  EXPECT_TRUE(clock.synchronized());
  EXPECT_DOUBLE_EQ(clock.realTimeFactor(), 2.0);
  EXPECT_FALSE(clock.waitUntil(1000.0, 10ms));
  publisher.join();
  EXPECT_EQ(clock.statistics().rejections.total(), 0u);
}

}  // namespace
}  // namespace mrnav::dds
