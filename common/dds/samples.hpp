#pragma once
/// Domain-side values of every message family (idl/*.idl): SI units, Eigen vectors and the
/// common/ value types (geometry::AlignedBox, geometry::Hyperplane, splines::PiecewiseBezier).
/// A received sample is only turned into one of these after validation (validation.hpp).
/// No Fast DDS and no generated code here.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "geometry/hyperplane.hpp"
#include "splines/piecewise_bezier.hpp"

namespace mrnav::dds {

/// Robot id of samples that belong to no robot (msgs::NO_ROBOT).
inline constexpr RobotId kNoRobot{0xFFFFFFFFu};

/// Frame names of Header::frame_id (idl/common_types.idl).
namespace frames {
inline constexpr const char* kWorld = "world";  ///< inertial, z up, metres
inline constexpr const char* kBody = "body";    ///< vehicle, x forward, y left, z up
inline constexpr const char* kNone = "";        ///< samples without geometry
}  // namespace frames

/// Which clock a stamp comes from.
enum class TimeSource { kSim, kWall };
[[nodiscard]] const char* toString(TimeSource s);

/// Header of every sample (msgs::Header); times as seconds since the clock's epoch.
struct SampleHeader {
  double stamp_s{0.0};  ///< [s], >= 0
  TimeSource time_source{TimeSource::kSim};
  RobotId robot_id{kNoRobot};
  std::string frame_id{frames::kWorld};
  std::uint64_t seq{0};  ///< per-writer counter; Writer::write() fills it
};

/// Simulation clock tick (msgs::Clock).
struct ClockSample {
  SampleHeader header{0.0, TimeSource::kSim, kNoRobot, frames::kNone, 0};
  double wall_time_s{0.0};       ///< POSIX wall time of publication [s]
  double real_time_factor{1.0};  ///< [-], > 0
};

/// Robot state (msgs::Odometry).
struct OdometrySample {
  SampleHeader header;
  Vector3 position{Vector3::Zero()};                               ///< [m], world
  Vector3 velocity{Vector3::Zero()};                               ///< [m/s], world
  Vector3 acceleration{Vector3::Zero()};                           ///< [m/s^2], world
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};  ///< body -> world, unit
  Vector3 angular_velocity{Vector3::Zero()};                       ///< [rad/s], body
};

/// Motor speed command (msgs::MotorSpeeds).
struct MotorSpeedsSample {
  SampleHeader header{0.0, TimeSource::kSim, kNoRobot, frames::kBody, 0};
  std::array<double, 4> speeds_radps{};  ///< [rad/s], >= 0
};

/// One teammate (msgs::TeammateShapeState).
struct TeammateShapeStateSample {
  SampleHeader header;
  geometry::AlignedBox shape;         ///< R0 at the origin [m], world axes
  Vector3 position{Vector3::Zero()};  ///< [m], world
  Vector3 velocity{Vector3::Zero()};  ///< [m/s], world
};

/// One dynamic obstacle (msgs::ObstacleShapeState).
struct ObstacleShapeState {
  std::uint32_t obstacle_id{0};
  geometry::AlignedBox shape;         ///< at the origin [m], world axes
  Vector3 position{Vector3::Zero()};  ///< [m], world
  Vector3 velocity{Vector3::Zero()};  ///< [m/s], world
};

/// All dynamic obstacles at one instant (msgs::DynamicObstacleShapesStates).
struct DynamicObstaclesSample {
  SampleHeader header;
  std::vector<ObstacleShapeState> obstacles;
};

/// Static obstacle with its existence probability (msgs::StaticObstacle).
struct StaticObstacle {
  geometry::AlignedBox box;           ///< [m], world
  double existence_probability{1.0};  ///< [-], in [0, 1]
};

/// A static obstacle map (msgs::StaticObstacles).
struct StaticObstaclesSample {
  SampleHeader header;
  std::uint64_t map_version{0};
  std::vector<StaticObstacle> obstacles;
};

/// Movement models of Sec. 6.4.1.2.
enum class MovementModelKind { kGoalAttractive, kConstantVelocity, kRotating };
/// Interaction models of Sec. 6.4.1.2.
enum class InteractionModelKind { kNone, kRepulsive };
[[nodiscard]] const char* toString(MovementModelKind k);
[[nodiscard]] const char* toString(InteractionModelKind k);

/// One behaviour model B = (M, I) with its probability (msgs::BehaviorModel).
struct BehaviorModel {
  MovementModelKind movement{MovementModelKind::kConstantVelocity};
  Vector3 goal{Vector3::Zero()};             ///< [m], world (goal attractive)
  Vector3 velocity{Vector3::Zero()};         ///< [m/s], world (constant velocity)
  Vector3 rotation_center{Vector3::Zero()};  ///< [m], world (rotating)
  double desired_speed{0.0};                 ///< [m/s], >= 0
  InteractionModelKind interaction{InteractionModelKind::kNone};
  double repulsion_strength{0.0};  ///< [m^3/s], >= 0
  double probability{0.0};         ///< [-], in [0, 1]
};

/// Behaviour models of one obstacle; probabilities sum to <= 1.
struct ObstaclePrediction {
  std::uint32_t obstacle_id{0};
  std::vector<BehaviorModel> models;
};

/// Predictions of one robot (msgs::BehaviorPredictions).
struct BehaviorPredictionsSample {
  SampleHeader header;
  std::vector<ObstaclePrediction> predictions;
};

/// Half-space containing the ego robot and excluding `other` (msgs::SeparatingHyperplane).
struct SeparatingHyperplane {
  RobotId other{};
  geometry::Hyperplane plane;
};

/// Hyperplanes of one ego robot (msgs::SeparatingHyperplanes).
struct SeparatingHyperplanesSample {
  SampleHeader header;
  std::vector<SeparatingHyperplane> hyperplanes;
};

/// Planning-success signal (j, tau) of Sec. 5.5.3 (msgs::PlanningSignal).
struct PlanningSignalSample {
  SampleHeader header{0.0, TimeSource::kSim, kNoRobot, frames::kNone, 0};
  double planning_start_s{0.0};  ///< tau [s]
  std::uint64_t iteration{0};
};

/// A trajectory and the instant its local time 0 maps to (msgs::Trajectory).
struct TrajectorySample {
  SampleHeader header;
  double activation_time_s{0.0};  ///< [s], same clock as the header
  std::uint64_t plan_id{0};
  splines::PiecewiseBezier trajectory;  ///< non-empty
};

/// What a robot collided with.
enum class CollisionKind { kStaticObstacle, kDynamicObstacle, kTeammate, kWorkspace };
[[nodiscard]] const char* toString(CollisionKind k);

/// Collision reported by the world (msgs::CollisionEvent).
struct CollisionEventSample {
  SampleHeader header;
  CollisionKind kind{CollisionKind::kStaticObstacle};
  std::uint32_t other_id{kNoRobot.value};
  Vector3 position{Vector3::Zero()};  ///< [m], world
  double penetration_depth{0.0};      ///< [m], >= 0
  /// false: the contact of this kind began at header.stamp_s; true: it ended then (the first
  /// sample out of contact).
  bool ended{false};
};

/// Goal reached (msgs::GoalReachedEvent).
struct GoalReachedEventSample {
  SampleHeader header;
  Vector3 goal{Vector3::Zero()};  ///< [m], world
  std::uint32_t goal_index{0};
};

/// Process lifecycle states.
enum class LifecycleState { kStarting, kConfigured, kRunning, kStopping, kStopped, kFailed };
[[nodiscard]] const char* toString(LifecycleState s);

/// Process lifecycle step (msgs::LifecycleEvent).
struct LifecycleEventSample {
  SampleHeader header{0.0, TimeSource::kWall, kNoRobot, frames::kNone, 0};
  std::string process_name;
  LifecycleState state{LifecycleState::kStarting};
  std::string detail;
};

}  // namespace mrnav::dds
