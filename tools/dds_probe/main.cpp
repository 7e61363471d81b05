/// mrnav-dds-probe: one stand-alone participant on a running stack's domain, with or without DDS
/// Security credentials, that either listens to a topic or injects reference trajectories of a
/// chosen robot; prints one JSON object. The security system tests use it as the outsider (no
/// credentials) and as a robot that publishes another robot's trajectory (docs/security.md).
///
///   mrnav-dds-probe listen --topic odometry|reference_trajectory|teammate_shapes_and_states
///                   --seconds S  COMMON
///   mrnav-dds-probe inject --robot J --seconds S  COMMON
///   COMMON: --profile-file F... --profile P --domain D [--security DIR] [--partition NAME]
///
/// listen prints {"received": raw samples, "accepted": valid samples, "max_matched": writers};
/// inject prints {"writer": "created"|"refused", "written", "max_matched": readers, "error"}.
/// Injected trajectories carry plan_id kInjectedPlanId and hold the robot still at the origin
/// for 1000 s, so that a recording shows whether any was accepted. Exit codes: 0 ran, 2 bad
/// arguments or credentials, 1 the participant could not be created.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "dds/participant.hpp"
#include "dds/profiles.hpp"
#include "dds/reader.hpp"
#include "dds/topics.hpp"
#include "dds/writer.hpp"

namespace {

namespace dds = mrnav::dds;
namespace msgs = mrnav::msgs;
using SteadyClock = std::chrono::steady_clock;

constexpr std::uint64_t kInjectedPlanId = 4242424242ULL;

struct Options {
  std::vector<std::string> profile_files;
  std::string profile{"mrnav_link_clean_udp"};
  std::uint32_t domain{0};
  std::string security_dir;
  std::string partition;
  std::string topic{"odometry"};
  std::uint32_t robot{0};
  double seconds{5.0};
};

template <class Msg>
nlohmann::json listen(const dds::Participant& participant, const std::string& topic,
                      const std::string& profile, double seconds) {
  dds::Reader<Msg> reader(participant, topic, profile);
  std::int32_t max_matched = 0;
  std::uint64_t accepted = 0;
  const auto end = SteadyClock::now() + std::chrono::duration<double>(seconds);
  while (SteadyClock::now() < end) {
    reader.waitForData(std::chrono::milliseconds(100));
    accepted += reader.take().size();
    max_matched = std::max(max_matched, reader.statistics().endpoint.matched);
  }
  const dds::ReaderStatistics st = reader.statistics();
  return {{"topic", topic},
          {"received", st.endpoint.samples},
          {"accepted", accepted},
          {"max_matched", max_matched}};
}

nlohmann::json inject(const dds::Participant& participant, mrnav::RobotId robot, double seconds) {
  nlohmann::json out{{"topic", dds::topics::kReferenceTrajectory}, {"robot", robot.value}};
  std::unique_ptr<dds::Writer<msgs::Trajectory>> writer;
  try {
    writer = std::make_unique<dds::Writer<msgs::Trajectory>>(
        participant, dds::topics::kReferenceTrajectory, dds::qos::kTrajectoryWriter);
  } catch (const dds::DdsError& e) {
    out["writer"] = "refused";
    out["error"] = e.what();
    out["written"] = 0;
    out["max_matched"] = 0;
    return out;
  }
  out["writer"] = "created";
  dds::TrajectorySample sample;
  sample.header.robot_id = robot;
  sample.header.frame_id = dds::frames::kWorld;
  sample.plan_id = kInjectedPlanId;
  const mrnav::Points points(3, mrnav::Vector3::Zero());
  sample.trajectory = mrnav::splines::PiecewiseBezier({mrnav::splines::Bezier(points, 1000.0)});
  std::uint64_t written = 0;
  std::int32_t max_matched = 0;
  const auto start = SteadyClock::now();
  const auto end = start + std::chrono::duration<double>(seconds);
  while (SteadyClock::now() < end) {
    const double t = std::chrono::duration<double>(SteadyClock::now() - start).count();
    sample.header.stamp_s = t;
    sample.activation_time_s = t;
    written += writer->write(sample) ? 1 : 0;
    max_matched = std::max(max_matched, writer->status().matched);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  out["written"] = written;
  out["max_matched"] = max_matched;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"MRNAV DDS probe: listen to or inject into a running stack (docs/security.md)"};
  app.require_subcommand(1);
  const auto common = [&](CLI::App* sub) {
    sub->add_option("--profile-file", o.profile_files, "QoS profile XML file (repeatable)")
        ->required()
        ->check(CLI::ExistingFile);
    sub->add_option("--profile", o.profile, "participant profile")->capture_default_str();
    sub->add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
    sub->add_option("--security", o.security_dir, "identity directory of make-team.sh")
        ->check(CLI::ExistingDirectory);
    sub->add_option("--partition", o.partition, "partition to publish in (e.g. robot_2)");
    sub->add_option("--seconds", o.seconds, "how long to listen or inject [s]")
        ->check(CLI::Range(0.1, 3600.0));
  };
  CLI::App* listen_cmd = app.add_subcommand("listen", "count the samples of a topic");
  common(listen_cmd);
  listen_cmd->add_option("--topic", o.topic, "odometry | reference_trajectory | teammate_shapes_and_states")
      ->check(CLI::IsMember({"odometry", "reference_trajectory", "teammate_shapes_and_states"}));
  CLI::App* inject_cmd = app.add_subcommand("inject", "publish reference trajectories of --robot");
  common(inject_cmd);
  inject_cmd->add_option("--robot", o.robot, "robot id written into the trajectories")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const std::string& f : o.profile_files) {
      dds::loadProfileFile(f);
    }
    dds::ParticipantOptions options;
    options.domain_id = o.domain;
    options.name = "mrnav_dds_probe";
    options.security_dir = o.security_dir;
    options.publish_partition = o.partition;
    const dds::Participant participant(o.profile, options);
    nlohmann::json result;
    if (*listen_cmd) {
      if (o.topic == "odometry") {
        result = listen<msgs::Odometry>(participant, dds::topics::kOdometry, dds::qos::kStateReader,
                                        o.seconds);
      } else if (o.topic == "reference_trajectory") {
        result = listen<msgs::Trajectory>(participant, dds::topics::kReferenceTrajectory,
                                          dds::qos::kTrajectoryReader, o.seconds);
      } else {
        result = listen<msgs::TeammateShapeState>(participant, dds::topics::kTeammateShapesStates,
                                                  dds::qos::kStateReader, o.seconds);
      }
    } else {
      result = inject(participant, mrnav::RobotId{o.robot}, o.seconds);
    }
    result["secure"] = participant.secure();
    std::cout << result.dump() << std::endl;
    return 0;
  } catch (const dds::ProfileError& e) {
    std::cerr << "mrnav-dds-probe: " << e.what() << " (exit code 2)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mrnav-dds-probe: " << e.what() << " (exit code 1)\n";
    return 1;
  }
}
