#pragma once
/// Compile-time map from a generated message type to its Fast DDS TopicDataType and to its
/// domain sample type (samples.hpp). The PubSubTypes headers stay inside topic_types.cpp.

#include "dds/conversions.hpp"
#include "msgs/link_probe.h"

namespace eprosima::fastdds::dds {
class TopicDataType;
}  // namespace eprosima::fastdds::dds

namespace mrnav::dds {

/// Per-message facts: Sample (domain type), kHasHeader, and `createType()` (a new
/// TopicDataType, ownership to the caller).
template <class Msg>
struct MessageTraits;

#define MRNAV_DDS_MESSAGE(MSG, SAMPLE, HAS_HEADER)              \
  template <>                                                   \
  struct MessageTraits<MSG> {                                   \
    using Sample = SAMPLE;                                      \
    static constexpr bool kHasHeader = HAS_HEADER;              \
    static eprosima::fastdds::dds::TopicDataType* createType(); \
  }

MRNAV_DDS_MESSAGE(msgs::Clock, ClockSample, true);
MRNAV_DDS_MESSAGE(msgs::Odometry, OdometrySample, true);
MRNAV_DDS_MESSAGE(msgs::MotorSpeeds, MotorSpeedsSample, true);
MRNAV_DDS_MESSAGE(msgs::TeammateShapeState, TeammateShapeStateSample, true);
MRNAV_DDS_MESSAGE(msgs::DynamicObstacleShapesStates, DynamicObstaclesSample, true);
MRNAV_DDS_MESSAGE(msgs::StaticObstacles, StaticObstaclesSample, true);
MRNAV_DDS_MESSAGE(msgs::BehaviorPredictions, BehaviorPredictionsSample, true);
MRNAV_DDS_MESSAGE(msgs::SeparatingHyperplanes, SeparatingHyperplanesSample, true);
MRNAV_DDS_MESSAGE(msgs::PlanningSignal, PlanningSignalSample, true);
MRNAV_DDS_MESSAGE(msgs::Trajectory, TrajectorySample, true);
MRNAV_DDS_MESSAGE(msgs::CollisionEvent, CollisionEventSample, true);
MRNAV_DDS_MESSAGE(msgs::GoalReachedEvent, GoalReachedEventSample, true);
MRNAV_DDS_MESSAGE(msgs::LifecycleEvent, LifecycleEventSample, true);
MRNAV_DDS_MESSAGE(msgs::LinkProbe, msgs::LinkProbe, false);

#undef MRNAV_DDS_MESSAGE

/// Link probes travel as they are (no domain type, nothing to validate).
[[nodiscard]] inline msgs::LinkProbe toMessage(const msgs::LinkProbe& m) { return m; }
[[nodiscard]] inline Decoded<msgs::LinkProbe> fromMessage(const msgs::LinkProbe& m,
                                                          const ValidationContext&) {
  return Decoded<msgs::LinkProbe>::accept(m);
}

}  // namespace mrnav::dds
