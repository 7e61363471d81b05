#pragma once
/// Topic names and QoS profile names of the stack (architecture.md, "Processes and topics";
/// dissertation App. C). Code names profiles; deploy/qos/*.xml defines them.

#include <string>

#include "core/types.hpp"

namespace mrnav::dds {

namespace topics {
inline constexpr const char* kClock = "mrnav/clock";               ///< msgs::Clock, state
inline constexpr const char* kOdometry = "mrnav/odometry";         ///< keyed, state
inline constexpr const char* kMotorSpeeds = "mrnav/motor_speeds";  ///< keyed, command
/// Every robot's own shape and state (global, keyed by robot), state.
inline constexpr const char* kTeammateShapesStates = "mrnav/teammate_shapes_and_states";
/// All dynamic obstacles (global), state.
inline constexpr const char* kDynamicObstacles = "mrnav/dynamic_obstacle_shapes_and_states";
inline constexpr const char* kRealStaticObstacles = "mrnav/real_static_obstacles";    ///< map
inline constexpr const char* kPriorStaticObstacles = "mrnav/prior_static_obstacles";  ///< map
inline constexpr const char* kPredictions = "mrnav/dynamic_obstacle_predictions";     ///< state
inline constexpr const char* kHyperplanes = "mrnav/separating_hyperplanes";           ///< state
inline constexpr const char* kPlanningSignals = "mrnav/identified_planning_signals";  ///< signal
inline constexpr const char* kDesiredTrajectory = "mrnav/desired_trajectory";      ///< trajectory
inline constexpr const char* kReferenceTrajectory = "mrnav/reference_trajectory";  ///< trajectory
inline constexpr const char* kActiveTrajectory = "mrnav/active_reference_trajectory";
inline constexpr const char* kCollisions = "mrnav/collision_events";  ///< signal
inline constexpr const char* kGoals = "mrnav/goal_events";            ///< signal
inline constexpr const char* kLifecycle = "mrnav/lifecycle_events";   ///< signal
inline constexpr const char* kLinkProbe = "mrnav/link_probe";         ///< probe (linkcheck)

/// A robot's private copy of a relayed topic (object_tracker outputs):
/// "mrnav/robot_<id>/<last path element of topic>".
[[nodiscard]] std::string perRobot(RobotId robot, const std::string& topic);
}  // namespace topics

/// Profile names in deploy/qos/ (docs/links.md, deploy/qos/qos_classes.xml).
namespace qos {
inline constexpr const char* kStateWriter = "mrnav_state_writer";
inline constexpr const char* kStateReader = "mrnav_state_reader";
inline constexpr const char* kCommandWriter = "mrnav_command_writer";
inline constexpr const char* kCommandReader = "mrnav_command_reader";
inline constexpr const char* kSignalWriter = "mrnav_signal_writer";
inline constexpr const char* kSignalReader = "mrnav_signal_reader";
inline constexpr const char* kEventWriter = "mrnav_event_writer";
inline constexpr const char* kEventReader = "mrnav_event_reader";
inline constexpr const char* kTrajectoryWriter = "mrnav_trajectory_writer";
inline constexpr const char* kTrajectoryReader = "mrnav_trajectory_reader";
inline constexpr const char* kMapWriter = "mrnav_map_writer";
inline constexpr const char* kMapReader = "mrnav_map_reader";
inline constexpr const char* kProbeWriter = "mrnav_probe_writer";
inline constexpr const char* kProbeReader = "mrnav_probe_reader";
/// Participant profiles.
inline constexpr const char* kLinkClean = "mrnav_link_clean";
inline constexpr const char* kLinkCleanUdp = "mrnav_link_clean_udp";
inline constexpr const char* kLinkLossy = "mrnav_link_lossy";
inline constexpr const char* kLinkLossyFast = "mrnav_link_lossy_fast";
}  // namespace qos

}  // namespace mrnav::dds
