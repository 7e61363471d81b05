#include "prediction/behavior_predictor.hpp"

#include <cmath>
#include <memory>
#include <sstream>
#include <utility>

#include "prediction/behavior_models.hpp"
#include "prediction/predictor_fits.hpp"

namespace mrnav::prediction {
namespace {

bool finite(const Observation& o) {
  return std::isfinite(o.t) && o.obstacle_position.allFinite() && o.obstacle_velocity.allFinite() &&
         o.robot_position.allFinite() && o.robot_velocity.allFinite();
}

bool validBox(const Vector3& lo, const Vector3& hi) {
  return lo.allFinite() && hi.allFinite() && (lo.array() <= hi.array()).all();
}

std::string boxText(const Vector3& lo, const Vector3& hi) {
  std::ostringstream s;
  s << "[" << lo.transpose() << "] .. [" << hi.transpose() << "]";
  return s.str();
}

}  // namespace

void PredictorConfig::validate(core::Violations& out, const std::string& path) const {
  using core::joinPath;
  out.require(history_length >= 2 && history_length <= 10000, joinPath(path, "history_length"), "in [2, 10000]",
              history_length);
  out.require(std::isfinite(softmax_base) && softmax_base > 0.0 && softmax_base < 1.0,
              joinPath(path, "softmax_base"), "in (0, 1)", softmax_base);
  out.require(validBox(goal_box_min, goal_box_max), joinPath(path, "goal_box_min"),
              "finite and <= goal_box_max per axis", boxText(goal_box_min, goal_box_max));
  out.require(validBox(rotation_center_box_min, rotation_center_box_max), joinPath(path, "rotation_center_box_min"),
              "finite and <= rotation_center_box_max per axis",
              boxText(rotation_center_box_min, rotation_center_box_max));
  out.require(std::isfinite(max_desired_speed) && max_desired_speed > 0.0 && max_desired_speed <= 1000.0,
              joinPath(path, "max_desired_speed"), "in (0, 1000]", max_desired_speed);
  out.require(std::isfinite(max_repulsion_strength) && max_repulsion_strength >= 0.0 && max_repulsion_strength <= 1e6,
              joinPath(path, "max_repulsion_strength"), "in [0, 1e6]", max_repulsion_strength);
  out.require(std::isfinite(min_repulsion_strength) && min_repulsion_strength >= -1e6 &&
                  min_repulsion_strength <= max_repulsion_strength,
              joinPath(path, "min_repulsion_strength"), "in [-1e6, max_repulsion_strength]", min_repulsion_strength);
  out.require(std::isfinite(rotation_fit_smoothing) && rotation_fit_smoothing > 0.0 && rotation_fit_smoothing <= 1e3,
              joinPath(path, "rotation_fit_smoothing"), "in (0, 1000]", rotation_fit_smoothing);
  out.require(fit_max_iterations >= 1 && fit_max_iterations <= 1000, joinPath(path, "fit_max_iterations"),
              "in [1, 1000]", fit_max_iterations);
  out.require(refinement_rounds >= 0 && refinement_rounds <= 10, joinPath(path, "refinement_rounds"), "in [0, 10]",
              refinement_rounds);
}

BehaviorPredictor::BehaviorPredictor(PredictorConfig config) : config_(std::move(config)) {
  core::Violations violations;
  config_.validate(violations, "prediction");
  violations.throwIfAny();
}

bool BehaviorPredictor::observe(std::uint32_t id, const Observation& observation) {
  if (!finite(observation)) {
    return false;
  }
  std::deque<Observation>& history = histories_[id];
  if (!history.empty() && !(observation.t > history.back().t)) {
    return false;
  }
  history.push_back(observation);
  while (history.size() > static_cast<std::size_t>(config_.history_length)) {
    history.pop_front();
  }
  return true;
}

Prediction BehaviorPredictor::predict(std::uint32_t id) const {
  Prediction out;
  const auto it = histories_.find(id);
  if (it == histories_.end() || it->second.size() < 2) {
    return out;
  }
  const FitInput input = makeFitInput(it->second);
  const GoalAttractiveFit goal = fitGoalAttractiveRepulsive(input, config_);
  const ConstantVelocityFit constant = fitConstantVelocityRepulsive(input, config_);
  const RotatingFit rotating = fitRotatingRepulsive(input, config_);

  const auto add = [&](std::shared_ptr<const planning::MovementModel> movement, double repulsion) {
    planning::BehaviorHypothesis h;
    h.movement = std::move(movement);
    h.interaction = std::make_shared<RepulsiveInteraction>(repulsion);
    const double error = averageVelocityError(h, input);
    if (std::isfinite(error)) {
      out.behaviors.push_back(std::move(h));
      out.errors.push_back(error);
    }
  };
  add(std::make_shared<GoalAttractiveMovement>(goal.goal, goal.speed), goal.repulsion);
  add(std::make_shared<ConstantVelocityMovement>(constant.velocity), constant.repulsion);
  add(std::make_shared<RotatingMovement>(rotating.center, rotating.speed), rotating.repulsion);

  const std::vector<double> probabilities = softmaxProbabilities(out.errors, config_.softmax_base);
  for (std::size_t j = 0; j < out.behaviors.size(); ++j) {
    out.behaviors[j].probability = probabilities[j];
  }
  return out;
}

void BehaviorPredictor::forget(std::uint32_t id) { histories_.erase(id); }

}  // namespace mrnav::prediction
