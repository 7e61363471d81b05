/// Hostile-input fuzz test of the middleware boundary (docs/security.md, "Hostile and malformed
/// input"): for every IDL type, random valid samples are serialised with the generated CDR type
/// support and then mutated (NaN/Inf and extreme doubles, huge or wrong sequence lengths, robot
/// ids outside the team, negative or denormalised times, bit flips, truncation, trailing junk)
/// before Fast CDR deserialises them and fromMessage() validates them, as a Reader does. Message-
/// level mutations add what byte edits rarely produce (non-unit quaternions, key/header
/// mismatch, huge but well-formed sequences). Nothing may crash or hang (ctest timeout; the
/// sanitizer build in tests/run.sh), unmutated seeds must be accepted, and every rejection is
/// counted by reason. A SimClock fed hostile ticks over DDS keeps its last good time.

#include <gtest/gtest.h>

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "dds/conversions.hpp"
#include "dds/participant.hpp"
#include "dds/profiles.hpp"
#include "dds/sim_clock.hpp"
#include "dds/topic_types.hpp"
#include "dds/topics.hpp"
#include "dds/writer.hpp"
#include "msgs/link_probe.h"

namespace mrnav::dds {
namespace {

using Rng = std::mt19937_64;
constexpr std::uint32_t kRobots = 8;
/// Samples per IDL type (13 validated types + the link probe): 14 x 7500 > 10^5.
constexpr int kSamplesPerType = 7500;

double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
Vector3 point(Rng& rng) { return {uniform(rng, -20, 20), uniform(rng, -20, 20), uniform(rng, 0, 5)}; }
geometry::AlignedBox box(Rng& rng) {
  const Vector3 c = point(rng);
  return geometry::AlignedBox(c, c + Vector3(uniform(rng, 0.1, 2), uniform(rng, 0.1, 2), uniform(rng, 0.1, 2)));
}
SampleHeader header(Rng& rng, RobotId robot, const char* frame) {
  return {uniform(rng, 0, 1000), TimeSource::kSim, robot, frame, rng() % 100000};
}
RobotId someRobot(Rng& rng) { return RobotId{static_cast<std::uint32_t>(rng() % kRobots)}; }

splines::PiecewiseBezier bezier(Rng& rng, std::size_t pieces) {
  std::vector<splines::Bezier> out;
  for (std::size_t i = 0; i < pieces; ++i) {
    Points cps(1 + rng() % 8);
    for (auto& p : cps) {
      p = point(rng);
    }
    out.emplace_back(cps, uniform(rng, 0.1, 3));
  }
  return splines::PiecewiseBezier(out);
}

// Random valid domain samples, one generator per message family.
ClockSample seed(Rng& rng, ClockSample s) {
  s.header.stamp_s = uniform(rng, 0, 1000);
  s.wall_time_s = uniform(rng, 1.6e9, 1.8e9);
  s.real_time_factor = uniform(rng, 0.1, 2);
  return s;
}
OdometrySample seed(Rng& rng, OdometrySample s) {
  s.header = header(rng, someRobot(rng), frames::kWorld);
  s.position = point(rng);
  s.velocity = Vector3::Random();
  s.acceleration = Vector3::Random();
  s.orientation = Eigen::Quaterniond(Eigen::Vector4d::Random().normalized());
  s.angular_velocity = Vector3::Random();
  return s;
}
MotorSpeedsSample seed(Rng& rng, MotorSpeedsSample s) {
  s.header = header(rng, someRobot(rng), frames::kBody);
  for (double& w : s.speeds_radps) {
    w = uniform(rng, 0, 1000);
  }
  return s;
}
TeammateShapeStateSample seed(Rng& rng, TeammateShapeStateSample s) {
  s.header = header(rng, someRobot(rng), frames::kWorld);
  s.shape = geometry::AlignedBox(Vector3(-0.2, -0.2, -0.1), Vector3(0.2, 0.2, 0.1));
  s.position = point(rng);
  s.velocity = Vector3::Random();
  return s;
}
DynamicObstaclesSample seed(Rng& rng, DynamicObstaclesSample s) {
  s.header = header(rng, kNoRobot, frames::kWorld);
  for (std::uint32_t i = 0; i < rng() % 6; ++i) {
    s.obstacles.push_back({i, geometry::AlignedBox(Vector3(-0.3, -0.3, -0.3), Vector3(0.3, 0.3, 0.3)),
                           point(rng), Vector3::Random()});
  }
  return s;
}
StaticObstaclesSample seed(Rng& rng, StaticObstaclesSample s) {
  s.header = header(rng, kNoRobot, frames::kWorld);
  s.map_version = rng() % 10;
  for (std::uint32_t i = 0; i < rng() % 10; ++i) {
    s.obstacles.push_back({box(rng), uniform(rng, 0, 1)});
  }
  return s;
}
BehaviorPredictionsSample seed(Rng& rng, BehaviorPredictionsSample s) {
  s.header = header(rng, someRobot(rng), frames::kWorld);
  for (std::uint32_t i = 0; i < rng() % 4; ++i) {
    ObstaclePrediction p;
    p.obstacle_id = i;
    const std::size_t models = 1 + rng() % 3;
    for (std::size_t m = 0; m < models; ++m) {
      BehaviorModel b;
      b.movement = static_cast<MovementModelKind>(rng() % 3);
      b.goal = point(rng);
      b.velocity = Vector3::Random();
      b.rotation_center = point(rng);
      b.desired_speed = uniform(rng, 0, 2);
      b.interaction = static_cast<InteractionModelKind>(rng() % 2);
      b.repulsion_strength = uniform(rng, 0, 1);
      b.probability = 1.0 / static_cast<double>(models);
      p.models.push_back(b);
    }
    s.predictions.push_back(p);
  }
  return s;
}
SeparatingHyperplanesSample seed(Rng& rng, SeparatingHyperplanesSample s) {
  const RobotId ego = someRobot(rng);
  s.header = header(rng, ego, frames::kWorld);
  for (std::uint32_t j = 0; j < kRobots; ++j) {
    if (j != ego.value && rng() % 2 == 0) {
      s.hyperplanes.push_back({RobotId{j}, geometry::Hyperplane(Vector3::Random().normalized(), uniform(rng, -5, 5))});
    }
  }
  return s;
}
PlanningSignalSample seed(Rng& rng, PlanningSignalSample s) {
  s.header = header(rng, someRobot(rng), frames::kNone);
  s.planning_start_s = uniform(rng, 0, 1000);
  s.iteration = rng() % 10000;
  return s;
}
TrajectorySample seed(Rng& rng, TrajectorySample s) {
  s.header = header(rng, someRobot(rng), frames::kWorld);
  s.activation_time_s = s.header.stamp_s + 0.1;
  s.plan_id = rng() % 1000;
  s.trajectory = bezier(rng, 1 + rng() % 4);
  return s;
}
CollisionEventSample seed(Rng& rng, CollisionEventSample s) {
  s.header = header(rng, someRobot(rng), frames::kWorld);
  s.kind = static_cast<CollisionKind>(rng() % 4);
  s.other_id = static_cast<std::uint32_t>(rng() % kRobots);
  s.position = point(rng);
  s.penetration_depth = uniform(rng, 0, 0.1);
  return s;
}
GoalReachedEventSample seed(Rng& rng, GoalReachedEventSample s) {
  s.header = header(rng, someRobot(rng), frames::kWorld);
  s.goal = point(rng);
  s.goal_index = static_cast<std::uint32_t>(rng() % 4);
  return s;
}
LifecycleEventSample seed(Rng& rng, LifecycleEventSample s) {
  s.header.robot_id = someRobot(rng);
  s.header.stamp_s = uniform(rng, 1.6e9, 1.8e9);
  s.process_name = "medium_horizon_planner";
  s.state = static_cast<LifecycleState>(rng() % 6);
  s.detail = std::string(rng() % 40, 'x');
  return s;
}

/// What happened to each fuzzed sample of one type.
struct Tally {
  std::uint64_t samples{0};
  std::uint64_t undecodable{0};  ///< Fast CDR refused the bytes (as a DataReader would)
  std::uint64_t accepted{0};
  RejectionCounters rejections;
};

/// CDR bytes of a message, through the generated type support (what travels in a DATA).
template <class Msg>
std::vector<unsigned char> serialise(eprosima::fastdds::dds::TopicDataType& type, Msg& m) {
  const std::uint32_t size = type.getSerializedSizeProvider(&m)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  EXPECT_TRUE(type.serialize(&m, &payload));
  return std::vector<unsigned char>(payload.data, payload.data + payload.length);
}

/// Byte-level mutations, CDR-aware: overwrite 8-byte-aligned slots with special doubles and
/// 4-byte-aligned slots with special integers (sequence lengths, robot ids, seconds), flip
/// bits, truncate, append. Offsets count from the CDR body (after the 4-byte encapsulation).
void mutate(Rng& rng, std::vector<unsigned char>& bytes) {
  static const std::array<double, 9> kDoubles = {
      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(), 1e300, -1e300, std::numeric_limits<double>::denorm_min(),
      -0.0, 2.0, 1e12};
  static const std::array<std::uint32_t, 11> kInts = {0u, 1u, 7u, kRobots, 0xFFFFFFFEu, 0xFFFFFFFFu,
                                                      0x7FFFFFFFu, 0x80000000u, 1000000u, 1000000000u, 0x10000u};
  const std::size_t body = bytes.size() > 4 ? bytes.size() - 4 : 0;
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits && body > 0; ++e) {
    switch (rng() % 6) {
      case 0: {  // special double at an 8-aligned body offset
        if (body >= 8) {
          const std::size_t at = 4 + 8 * (rng() % (body / 8));
          const double d = kDoubles[rng() % kDoubles.size()];
          std::memcpy(&bytes[at], &d, sizeof d);
        }
        break;
      }
      case 1:    // special integer (sequence length, id, seconds) at a 4-aligned offset
      case 2: {  // (twice as likely: lengths and ids are where decoders go wrong)
        if (body >= 4) {
          const std::size_t at = 4 + 4 * (rng() % (body / 4));
          const std::uint32_t v = kInts[rng() % kInts.size()];
          std::memcpy(&bytes[at], &v, sizeof v);
        }
        break;
      }
      case 3:  // bit flip
        bytes[4 + rng() % body] ^= static_cast<unsigned char>(1u << (rng() % 8));
        break;
      case 4:  // truncation
        bytes.resize(4 + rng() % body);
        break;
      default:  // trailing junk
        for (std::size_t i = 0, n = 1 + rng() % 64; i < n; ++i) {
          bytes.push_back(static_cast<unsigned char>(rng()));
        }
        break;
    }
  }
}

/// Deserialises `bytes` as a DataReader would and validates the result; counts the outcome.
template <class Msg>
void decode(eprosima::fastdds::dds::TopicDataType& type, const std::vector<unsigned char>& bytes,
            const ValidationContext& context, Tally& tally) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  Msg m;
  ++tally.samples;
  bool ok = false;
  try {
    ok = type.deserialize(&payload, &m);
  } catch (const std::exception&) {  // bad_alloc and Fast CDR exceptions the type lets through
    ok = false;
  }
  if (!ok) {
    ++tally.undecodable;
    return;
  }
  if constexpr (!std::is_same_v<Msg, msgs::LinkProbe>) {
    const auto d = fromMessage(m, context);
    if (d.ok()) {
      ++tally.accepted;
    } else {
      tally.rejections.add(d.reason, d.detail);
    }
  } else {
    ++tally.accepted;  // the probe carries no domain meaning: decoding is the whole check
  }
}

/// Message-level mutations that byte edits rarely produce; applied to a generated message.
template <class Msg>
void mutateMessage(Rng& rng, Msg& m) {
  switch (rng() % 5) {
    case 0:  // robot outside the team, or the key disagreeing with the header
      m.header().robot_id(kRobots + static_cast<std::uint32_t>(rng() % 100));
      break;
    case 1:  // time going backwards past zero, or nanoseconds out of range
      if (rng() % 2 == 0) {
        m.header().stamp().sec(-static_cast<std::int32_t>(1 + rng() % 1000));
      } else {
        m.header().stamp().nanosec(1000000000u + static_cast<std::uint32_t>(rng() % 1000));
      }
      break;
    case 2:  // wrong frame
      m.header().frame_id(rng() % 2 == 0 ? "mars" : std::string(1000, 'f'));
      break;
    default:
      if constexpr (std::is_same_v<Msg, msgs::Odometry>) {  // non-unit quaternion
        m.orientation().w(m.orientation().w() * uniform(rng, 1.1, 10) + 0.5);
      } else if constexpr (std::is_same_v<Msg, msgs::Trajectory>) {  // huge sequence
        m.pieces().resize(10001 + rng() % 20000, m.pieces().front());
      } else if constexpr (std::is_same_v<Msg, msgs::StaticObstacles>) {
        msgs::StaticObstacle o;
        o.existence_probability(1.5);
        m.obstacles().push_back(o);
      }
      if constexpr (MessageTraits<Msg>::kHasHeader) {
        m.header().robot_id(m.header().robot_id() + 1);  // key mismatch where the type is keyed
      }
      break;
  }
}

template <class Msg, class Sample>
Tally fuzzType(std::uint64_t seed_value) {
  Rng rng(seed_value);
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(MessageTraits<Msg>::createType());
  const ValidationContext context{RobotRegistry::firstN(kRobots), {}};
  Tally tally;
  for (int i = 0; i < kSamplesPerType; ++i) {
    Msg m = toMessage(seed(rng, Sample{}));
    const int mode = static_cast<int>(i % 8);
    if (mode == 0) {  // the seed itself: must decode and be accepted
      const std::uint64_t accepted = tally.accepted;
      decode<Msg>(*type, serialise(*type, m), context, tally);
      EXPECT_EQ(tally.accepted, accepted + 1) << "valid seed " << i << " refused: " << tally.rejections.last_detail;
      continue;
    }
    if (mode <= 2) {
      mutateMessage(rng, m);
    }
    std::vector<unsigned char> bytes = serialise(*type, m);
    if (mode >= 2) {
      mutate(rng, bytes);
    }
    decode<Msg>(*type, bytes, context, tally);
  }
  return tally;
}

Tally fuzzProbe(std::uint64_t seed_value) {
  Rng rng(seed_value);
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(MessageTraits<msgs::LinkProbe>::createType());
  Tally tally;
  for (int i = 0; i < kSamplesPerType; ++i) {
    msgs::LinkProbe m;
    m.seq(rng());
    m.send_wall_time_ns(static_cast<std::int64_t>(rng() >> 1));
    m.writer_index(static_cast<std::uint32_t>(rng() % 32));
    m.padding(std::vector<std::uint8_t>(rng() % 256, 7));
    std::vector<unsigned char> bytes = serialise(*type, m);
    if (i % 8 != 0) {
      mutate(rng, bytes);
    }
    decode<msgs::LinkProbe>(*type, bytes, {}, tally);
  }
  return tally;
}

void report(const std::string& name, const Tally& t, std::map<RejectReason, std::uint64_t>& totals) {
  std::cout << name << ": " << t.samples << " samples, " << t.accepted << " accepted, " << t.undecodable
            << " undecodable";
  for (std::size_t r = 0; r < kRejectReasonCount; ++r) {
    if (t.rejections.by_reason[r] > 0) {
      std::cout << ", " << toString(static_cast<RejectReason>(r)) << " " << t.rejections.by_reason[r];
      totals[static_cast<RejectReason>(r)] += t.rejections.by_reason[r];
    }
  }
  std::cout << "\n";
  EXPECT_EQ(t.samples, static_cast<std::uint64_t>(kSamplesPerType)) << name;
  std::uint64_t rejected = 0;
  for (const auto n : t.rejections.by_reason) {
    rejected += n;
  }
  EXPECT_EQ(t.accepted + t.undecodable + rejected, t.samples) << name << ": every sample is accounted for";
  EXPECT_GT(rejected + t.undecodable, 0u) << name << ": the mutations were refused somewhere";
}

TEST(DdsFuzz, EveryIdlTypeSurvivesRandomAndMutatedSamples) {
  std::map<RejectReason, std::uint64_t> totals;
  std::uint64_t samples = 0;
  const auto run = [&](const std::string& name, const Tally& t) {
    report(name, t, totals);
    samples += t.samples;
  };
  run("Clock", fuzzType<msgs::Clock, ClockSample>(1));
  run("Odometry", fuzzType<msgs::Odometry, OdometrySample>(2));
  run("MotorSpeeds", fuzzType<msgs::MotorSpeeds, MotorSpeedsSample>(3));
  run("TeammateShapeState", fuzzType<msgs::TeammateShapeState, TeammateShapeStateSample>(4));
  run("DynamicObstacleShapesStates", fuzzType<msgs::DynamicObstacleShapesStates, DynamicObstaclesSample>(5));
  run("StaticObstacles", fuzzType<msgs::StaticObstacles, StaticObstaclesSample>(6));
  run("BehaviorPredictions", fuzzType<msgs::BehaviorPredictions, BehaviorPredictionsSample>(7));
  run("SeparatingHyperplanes", fuzzType<msgs::SeparatingHyperplanes, SeparatingHyperplanesSample>(8));
  run("PlanningSignal", fuzzType<msgs::PlanningSignal, PlanningSignalSample>(9));
  run("Trajectory", fuzzType<msgs::Trajectory, TrajectorySample>(10));
  run("CollisionEvent", fuzzType<msgs::CollisionEvent, CollisionEventSample>(11));
  run("GoalReachedEvent", fuzzType<msgs::GoalReachedEvent, GoalReachedEventSample>(12));
  run("LifecycleEvent", fuzzType<msgs::LifecycleEvent, LifecycleEventSample>(13));
  run("LinkProbe", fuzzProbe(14));
  EXPECT_GE(samples, 100000u);
  // The hostile classes of the issue each reached the validator and were counted by reason.
  for (const RejectReason r : {RejectReason::kNonFinite, RejectReason::kBadSize, RejectReason::kUnknownRobot,
                               RejectReason::kKeyMismatch, RejectReason::kBadTime, RejectReason::kBadFrame,
                               RejectReason::kInvalidGeometry, RejectReason::kOutOfRange,
                               RejectReason::kBadDuration}) {
    EXPECT_GT(totals[r], 0u) << "no sample was rejected as " << toString(r);
  }
}

/// A service's time keeps its last good state: hostile clock ticks (time going backwards,
/// negative seconds, nanoseconds out of range, NaN rate) published over DDS leave SimClock at
/// the last valid tick, and a later valid tick still advances it.
TEST(DdsFuzz, SimClockKeepsItsLastGoodTimeUnderHostileTicks) {
  loadProfileDirectory(MRNAV_QOS_DIR);
  ParticipantOptions options;
  options.domain_id = 150 + static_cast<std::uint32_t>(::getpid() % 60);
  options.name = "fuzz_clock";
  const Participant participant(qos::kLinkCleanUdp, options);
  const std::string topic = "mrnav_fuzz/" + std::to_string(::getpid()) + "/clock";
  SimClock clock(participant, topic);
  Writer<msgs::Clock> writer(participant, topic, qos::kStateWriter);
  ASSERT_TRUE(writer.waitForMatched(1, std::chrono::seconds(20)));

  const auto tick = [&](std::int32_t sec, std::uint32_t nanosec, double rtf) {
    msgs::Clock m = toMessage(ClockSample{});
    m.header().stamp().sec(sec);
    m.header().stamp().nanosec(nanosec);
    m.real_time_factor(rtf);
    ASSERT_TRUE(writer.writeMessage(m));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  };
  const auto settle = [&](double expected) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (clock.now() != expected && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return clock.now();
  };
  tick(10, 0, 1.0);
  ASSERT_EQ(settle(10.0), 10.0);
  Rng rng(99);
  for (int i = 0; i < 200; ++i) {
    switch (i % 4) {
      case 0:
        tick(static_cast<std::int32_t>(rng() % 10), 0, 1.0);  // backwards
        break;
      case 1:
        tick(-static_cast<std::int32_t>(1 + rng() % 100), 0, 1.0);  // negative
        break;
      case 2:
        tick(11, 1000000000u + static_cast<std::uint32_t>(rng() % 100), 1.0);  // nanosec >= 1e9
        break;
      default:
        tick(12, 0, std::numeric_limits<double>::quiet_NaN());  // NaN rate
        break;
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(clock.now(), 10.0) << "hostile ticks moved the clock";
  const ReaderStatistics st = clock.statistics();
  std::uint64_t rejected = 0;
  for (const auto n : st.rejections.by_reason) {
    rejected += n;
  }
  EXPECT_GT(rejected, 0u) << "invalid ticks are counted";
  tick(13, 500000000u, 1.0);
  EXPECT_EQ(settle(13.5), 13.5) << "a valid tick after the hostile ones still advances the clock";
}

}  // namespace
}  // namespace mrnav::dds
