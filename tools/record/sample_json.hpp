#pragma once
/// JSON form of every domain sample (dds/samples.hpp) in recordings: SI units, vectors as
/// [x, y, z], enums by their toString() names. docs/deploy.md lists the line format.

#include "dds/samples.hpp"
#include "msgs/link_probe.h"
#include "recording/trajectory_json.hpp"

#include <nlohmann/json.hpp>

namespace mrnav::record {

[[nodiscard]] nlohmann::json toJson(const Vector3& v);
[[nodiscard]] nlohmann::json toJson(const geometry::AlignedBox& b);
[[nodiscard]] nlohmann::json toJson(const dds::SampleHeader& h);
[[nodiscard]] nlohmann::json toJson(const dds::ClockSample& s);
[[nodiscard]] nlohmann::json toJson(const dds::OdometrySample& s);
[[nodiscard]] nlohmann::json toJson(const dds::MotorSpeedsSample& s);
[[nodiscard]] nlohmann::json toJson(const dds::TeammateShapeStateSample& s);
[[nodiscard]] nlohmann::json toJson(const dds::DynamicObstaclesSample& s);
[[nodiscard]] nlohmann::json toJson(const dds::StaticObstaclesSample& s);
[[nodiscard]] nlohmann::json toJson(const dds::BehaviorPredictionsSample& s);
[[nodiscard]] nlohmann::json toJson(const dds::SeparatingHyperplanesSample& s);
[[nodiscard]] nlohmann::json toJson(const dds::PlanningSignalSample& s);
[[nodiscard]] nlohmann::json toJson(const dds::TrajectorySample& s);
[[nodiscard]] nlohmann::json toJson(const dds::CollisionEventSample& s);
[[nodiscard]] nlohmann::json toJson(const dds::GoalReachedEventSample& s);
[[nodiscard]] nlohmann::json toJson(const dds::LifecycleEventSample& s);

/// Parses "[x, y, z]" (recording::vectorFromJson); throws recording::JsonFormatError on a
/// malformed value. Trajectories ("pieces") are recording::trajectoryToJson's form.
[[nodiscard]] Vector3 vectorFromJson(const nlohmann::json& j);

}  // namespace mrnav::record
