#include "dds/topic_types.hpp"

#include "msgs/behavior_predictionsPubSubTypes.h"
#include "msgs/clockPubSubTypes.h"
#include "msgs/eventsPubSubTypes.h"
#include "msgs/hyperplanesPubSubTypes.h"
#include "msgs/link_probePubSubTypes.h"
#include "msgs/motor_speedsPubSubTypes.h"
#include "msgs/odometryPubSubTypes.h"
#include "msgs/planning_signalPubSubTypes.h"
#include "msgs/shapes_statesPubSubTypes.h"
#include "msgs/static_obstaclesPubSubTypes.h"
#include "msgs/trajectoryPubSubTypes.h"

namespace mrnav::dds {

#define MRNAV_DDS_TYPE_FACTORY(MSG)                                         \
  eprosima::fastdds::dds::TopicDataType* MessageTraits<MSG>::createType() { \
    return new MSG##PubSubType();                                           \
  }

MRNAV_DDS_TYPE_FACTORY(msgs::Clock)
MRNAV_DDS_TYPE_FACTORY(msgs::Odometry)
MRNAV_DDS_TYPE_FACTORY(msgs::MotorSpeeds)
MRNAV_DDS_TYPE_FACTORY(msgs::TeammateShapeState)
MRNAV_DDS_TYPE_FACTORY(msgs::DynamicObstacleShapesStates)
MRNAV_DDS_TYPE_FACTORY(msgs::StaticObstacles)
MRNAV_DDS_TYPE_FACTORY(msgs::BehaviorPredictions)
MRNAV_DDS_TYPE_FACTORY(msgs::SeparatingHyperplanes)
MRNAV_DDS_TYPE_FACTORY(msgs::PlanningSignal)
MRNAV_DDS_TYPE_FACTORY(msgs::Trajectory)
MRNAV_DDS_TYPE_FACTORY(msgs::CollisionEvent)
MRNAV_DDS_TYPE_FACTORY(msgs::GoalReachedEvent)
MRNAV_DDS_TYPE_FACTORY(msgs::LifecycleEvent)
MRNAV_DDS_TYPE_FACTORY(msgs::LinkProbe)

#undef MRNAV_DDS_TYPE_FACTORY

}  // namespace mrnav::dds
