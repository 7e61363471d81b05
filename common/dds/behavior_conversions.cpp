#include "dds/behavior_conversions.hpp"

#include <memory>
#include <stdexcept>
#include <string>

#include "prediction/behavior_models.hpp"

namespace mrnav::dds {

ObstaclePrediction toSample(std::uint32_t obstacle_id, const prediction::Prediction& prediction) {
  ObstaclePrediction out;
  out.obstacle_id = obstacle_id;
  out.models.reserve(prediction.behaviors.size());
  for (const planning::BehaviorHypothesis& h : prediction.behaviors) {
    BehaviorModel m;
    m.probability = h.probability;
    if (const auto* g = dynamic_cast<const prediction::GoalAttractiveMovement*>(h.movement.get())) {
      m.movement = MovementModelKind::kGoalAttractive;
      m.goal = g->goal();
      m.desired_speed = g->speed();
    } else if (const auto* c = dynamic_cast<const prediction::ConstantVelocityMovement*>(h.movement.get())) {
      m.movement = MovementModelKind::kConstantVelocity;
      m.velocity = c->velocity();
    } else if (const auto* r = dynamic_cast<const prediction::RotatingMovement*>(h.movement.get())) {
      m.movement = MovementModelKind::kRotating;
      m.rotation_center = r->center();
      m.desired_speed = r->speed();
    } else {
      throw std::invalid_argument("toSample: obstacle " + std::to_string(obstacle_id) +
                                  " has a movement model without a BehaviorModel kind");
    }
    if (h.interaction == nullptr) {
      m.interaction = InteractionModelKind::kNone;
    } else if (const auto* i = dynamic_cast<const prediction::RepulsiveInteraction*>(h.interaction.get())) {
      m.interaction = InteractionModelKind::kRepulsive;
      m.repulsion_strength = i->strength();
    } else {
      throw std::invalid_argument("toSample: obstacle " + std::to_string(obstacle_id) +
                                  " has an interaction model without a BehaviorModel kind");
    }
    out.models.push_back(m);
  }
  return out;
}

std::vector<planning::BehaviorHypothesis> toHypotheses(const ObstaclePrediction& sample) {
  std::vector<planning::BehaviorHypothesis> out;
  out.reserve(sample.models.size());
  for (const BehaviorModel& m : sample.models) {
    planning::BehaviorHypothesis h;
    h.probability = m.probability;
    switch (m.movement) {
      case MovementModelKind::kGoalAttractive:
        h.movement = std::make_shared<prediction::GoalAttractiveMovement>(m.goal, m.desired_speed);
        break;
      case MovementModelKind::kConstantVelocity:
        h.movement = std::make_shared<prediction::ConstantVelocityMovement>(m.velocity);
        break;
      case MovementModelKind::kRotating:
        h.movement = std::make_shared<prediction::RotatingMovement>(m.rotation_center, m.desired_speed);
        break;
    }
    switch (m.interaction) {
      case InteractionModelKind::kNone:
        break;
      case InteractionModelKind::kRepulsive:
        h.interaction = std::make_shared<prediction::RepulsiveInteraction>(m.repulsion_strength);
        break;
    }
    out.push_back(std::move(h));
  }
  return out;
}

}  // namespace mrnav::dds
