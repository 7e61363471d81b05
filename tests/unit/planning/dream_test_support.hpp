#pragma once
/// Helpers shared by the DREAM tests (dream_search_test.cpp, dream_planner_test.cpp).

#include "geometry/aligned_box.hpp"
#include "planning/planner.hpp"
#include "prediction/behavior_models.hpp"

#include <memory>

namespace mrnav::planning::dream::test_support {

/// A 1 m cube obstacle at `position` with one constant-velocity behaviour hypothesis of
/// probability `probability` and a repulsive interaction of strength `repulsion`.
inline DynamicObstacle movingObstacle(const Vector3& position, const Vector3& velocity,
                                      double probability = 1.0, double repulsion = 0.0) {
  DynamicObstacle o;
  o.id = 1;
  o.shape = geometry::AlignedBox::fromCenterSize(Vector3::Zero(), Vector3::Constant(1.0));
  o.position = position;
  o.velocity = velocity;
  o.behaviors.push_back(BehaviorHypothesis{
      std::make_shared<prediction::ConstantVelocityMovement>(velocity),
      std::make_shared<prediction::RepulsiveInteraction>(repulsion), probability});
  return o;
}

}  // namespace mrnav::planning::dream::test_support
