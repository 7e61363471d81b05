#pragma once
/// Conversions between generated IDL types (mrnav::msgs, idl/*.idl) and domain samples
/// (samples.hpp). Outbound: toMessage() never fails for valid domain values. Inbound:
/// fromMessage() validates everything (finite numbers, sizes such as control points vs degree,
/// known robot ids, key = header robot id, frames, durations, ranges) and returns a rejection
/// reason instead of a value; it never throws.

#include "dds/samples.hpp"
#include "dds/validation.hpp"
#include "msgs/behavior_predictions.h"
#include "msgs/clock.h"
#include "msgs/common_types.h"
#include "msgs/events.h"
#include "msgs/hyperplanes.h"
#include "msgs/motor_speeds.h"
#include "msgs/odometry.h"
#include "msgs/planning_signal.h"
#include "msgs/shapes_states.h"
#include "msgs/static_obstacles.h"
#include "msgs/trajectory.h"

namespace mrnav::dds {

/// Seconds -> sec + nanosec (nanosec rounded, carried into sec).
[[nodiscard]] msgs::Time toTime(double seconds);
/// sec + nanosec -> seconds.
[[nodiscard]] double toSeconds(const msgs::Time& t);

[[nodiscard]] msgs::Header toMessage(const SampleHeader& h);
[[nodiscard]] msgs::Vector3 toMessage(const Vector3& v);
[[nodiscard]] msgs::AlignedBox toMessage(const geometry::AlignedBox& b);
/// One BezierPiece per piece: degree, duration, control points.
[[nodiscard]] std::vector<msgs::BezierPiece> toMessage(const splines::PiecewiseBezier& t);

[[nodiscard]] msgs::Clock toMessage(const ClockSample& s);
[[nodiscard]] msgs::Odometry toMessage(const OdometrySample& s);
[[nodiscard]] msgs::MotorSpeeds toMessage(const MotorSpeedsSample& s);
[[nodiscard]] msgs::TeammateShapeState toMessage(const TeammateShapeStateSample& s);
[[nodiscard]] msgs::DynamicObstacleShapesStates toMessage(const DynamicObstaclesSample& s);
[[nodiscard]] msgs::StaticObstacles toMessage(const StaticObstaclesSample& s);
[[nodiscard]] msgs::BehaviorPredictions toMessage(const BehaviorPredictionsSample& s);
[[nodiscard]] msgs::SeparatingHyperplanes toMessage(const SeparatingHyperplanesSample& s);
[[nodiscard]] msgs::PlanningSignal toMessage(const PlanningSignalSample& s);
[[nodiscard]] msgs::Trajectory toMessage(const TrajectorySample& s);
[[nodiscard]] msgs::CollisionEvent toMessage(const CollisionEventSample& s);
[[nodiscard]] msgs::GoalReachedEvent toMessage(const GoalReachedEventSample& s);
[[nodiscard]] msgs::LifecycleEvent toMessage(const LifecycleEventSample& s);

[[nodiscard]] Decoded<ClockSample> fromMessage(const msgs::Clock& m, const ValidationContext& c);
[[nodiscard]] Decoded<OdometrySample> fromMessage(const msgs::Odometry& m,
                                                  const ValidationContext& c);
[[nodiscard]] Decoded<MotorSpeedsSample> fromMessage(const msgs::MotorSpeeds& m,
                                                     const ValidationContext& c);
[[nodiscard]] Decoded<TeammateShapeStateSample> fromMessage(const msgs::TeammateShapeState& m,
                                                            const ValidationContext& c);
[[nodiscard]] Decoded<DynamicObstaclesSample> fromMessage(
    const msgs::DynamicObstacleShapesStates& m, const ValidationContext& c);
[[nodiscard]] Decoded<StaticObstaclesSample> fromMessage(const msgs::StaticObstacles& m,
                                                         const ValidationContext& c);
[[nodiscard]] Decoded<BehaviorPredictionsSample> fromMessage(const msgs::BehaviorPredictions& m,
                                                             const ValidationContext& c);
[[nodiscard]] Decoded<SeparatingHyperplanesSample> fromMessage(const msgs::SeparatingHyperplanes& m,
                                                               const ValidationContext& c);
[[nodiscard]] Decoded<PlanningSignalSample> fromMessage(const msgs::PlanningSignal& m,
                                                        const ValidationContext& c);
[[nodiscard]] Decoded<TrajectorySample> fromMessage(const msgs::Trajectory& m,
                                                    const ValidationContext& c);
[[nodiscard]] Decoded<CollisionEventSample> fromMessage(const msgs::CollisionEvent& m,
                                                        const ValidationContext& c);
[[nodiscard]] Decoded<GoalReachedEventSample> fromMessage(const msgs::GoalReachedEvent& m,
                                                          const ValidationContext& c);
[[nodiscard]] Decoded<LifecycleEventSample> fromMessage(const msgs::LifecycleEvent& m,
                                                        const ValidationContext& c);

}  // namespace mrnav::dds
