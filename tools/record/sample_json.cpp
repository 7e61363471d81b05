#include "record/sample_json.hpp"

namespace mrnav::record {

using nlohmann::json;

json toJson(const Vector3& v) { return recording::vectorToJson(v); }

json toJson(const geometry::AlignedBox& b) { return json{{"min", toJson(b.min())}, {"max", toJson(b.max())}}; }

json toJson(const dds::SampleHeader& h) {
  return json{{"stamp_s", h.stamp_s},
              {"time_source", dds::toString(h.time_source)},
              {"robot", h.robot_id.value},
              {"frame", h.frame_id},
              {"seq", h.seq}};
}

json toJson(const dds::ClockSample& s) {
  return json{{"header", toJson(s.header)}, {"wall_time_s", s.wall_time_s}, {"real_time_factor", s.real_time_factor}};
}

json toJson(const dds::OdometrySample& s) {
  const Eigen::Quaterniond& q = s.orientation;
  return json{{"header", toJson(s.header)},
              {"position", toJson(s.position)},
              {"velocity", toJson(s.velocity)},
              {"acceleration", toJson(s.acceleration)},
              {"orientation", json::array({q.w(), q.x(), q.y(), q.z()})},
              {"angular_velocity", toJson(s.angular_velocity)}};
}

json toJson(const dds::MotorSpeedsSample& s) {
  return json{{"header", toJson(s.header)}, {"speeds_radps", s.speeds_radps}};
}

json toJson(const dds::TeammateShapeStateSample& s) {
  return json{{"header", toJson(s.header)},
              {"shape", toJson(s.shape)},
              {"position", toJson(s.position)},
              {"velocity", toJson(s.velocity)}};
}

json toJson(const dds::DynamicObstaclesSample& s) {
  json obstacles = json::array();
  for (const dds::ObstacleShapeState& o : s.obstacles) {
    obstacles.push_back(json{{"id", o.obstacle_id},
                             {"shape", toJson(o.shape)},
                             {"position", toJson(o.position)},
                             {"velocity", toJson(o.velocity)}});
  }
  return json{{"header", toJson(s.header)}, {"obstacles", obstacles}};
}

json toJson(const dds::StaticObstaclesSample& s) {
  json obstacles = json::array();
  for (const dds::StaticObstacle& o : s.obstacles) {
    obstacles.push_back(json{{"box", toJson(o.box)}, {"existence_probability", o.existence_probability}});
  }
  return json{{"header", toJson(s.header)}, {"map_version", s.map_version}, {"obstacles", obstacles}};
}

json toJson(const dds::BehaviorPredictionsSample& s) {
  json predictions = json::array();
  for (const dds::ObstaclePrediction& p : s.predictions) {
    json models = json::array();
    for (const dds::BehaviorModel& m : p.models) {
      models.push_back(json{{"movement", dds::toString(m.movement)},
                            {"goal", toJson(m.goal)},
                            {"velocity", toJson(m.velocity)},
                            {"rotation_center", toJson(m.rotation_center)},
                            {"desired_speed", m.desired_speed},
                            {"interaction", dds::toString(m.interaction)},
                            {"repulsion_strength", m.repulsion_strength},
                            {"probability", m.probability}});
    }
    predictions.push_back(json{{"obstacle_id", p.obstacle_id}, {"models", models}});
  }
  return json{{"header", toJson(s.header)}, {"predictions", predictions}};
}

json toJson(const dds::SeparatingHyperplanesSample& s) {
  json planes = json::array();
  for (const dds::SeparatingHyperplane& h : s.hyperplanes) {
    planes.push_back(json{{"other", h.other.value}, {"normal", toJson(h.plane.normal())}, {"offset", h.plane.offset()}});
  }
  return json{{"header", toJson(s.header)}, {"hyperplanes", planes}};
}

json toJson(const dds::PlanningSignalSample& s) {
  return json{{"header", toJson(s.header)}, {"planning_start_s", s.planning_start_s}, {"iteration", s.iteration}};
}

json toJson(const dds::TrajectorySample& s) {
  return json{{"header", toJson(s.header)},
              {"activation_time_s", s.activation_time_s},
              {"plan_id", s.plan_id},
              {"duration_s", s.trajectory.duration()},
              {"pieces", recording::trajectoryToJson(s.trajectory)}};
}

json toJson(const dds::CollisionEventSample& s) {
  return json{{"header", toJson(s.header)},
              {"kind", dds::toString(s.kind)},
              {"other_id", s.other_id},
              {"position", toJson(s.position)},
              {"penetration_depth", s.penetration_depth},
              {"ended", s.ended}};
}

json toJson(const dds::GoalReachedEventSample& s) {
  return json{{"header", toJson(s.header)}, {"goal", toJson(s.goal)}, {"goal_index", s.goal_index}};
}

json toJson(const dds::LifecycleEventSample& s) {
  return json{{"header", toJson(s.header)},
              {"process", s.process_name},
              {"state", dds::toString(s.state)},
              {"detail", s.detail}};
}

Vector3 vectorFromJson(const json& j) { return recording::vectorFromJson(j); }

}  // namespace mrnav::record
