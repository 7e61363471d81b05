#pragma once
/// Conversions between the behaviour predictions of common/prediction (model objects with
/// probabilities) and the BehaviorPredictions sample values (idl/behavior_predictions.idl):
/// behavior_predictor publishes with toSample(), medium_horizon_planner rebuilds the hypotheses
/// with toHypotheses() (Sec. 6.2 behaviour models B = (M, I), Sec. 6.4.1.2 model kinds).

#include <cstdint>
#include <vector>

#include "dds/samples.hpp"
#include "planning/planner.hpp"
#include "prediction/behavior_predictor.hpp"

namespace mrnav::dds {

/// One obstacle's prediction as a sample. Throws std::invalid_argument for a hypothesis whose
/// movement is not one of prediction::{GoalAttractive,ConstantVelocity,Rotating}Movement or
/// whose interaction is neither null nor prediction::RepulsiveInteraction.
[[nodiscard]] ObstaclePrediction toSample(std::uint32_t obstacle_id, const prediction::Prediction& prediction);

/// The hypotheses of a (validated) sample, as prediction model objects. Throws
/// std::invalid_argument for values the model classes reject (negative speed or strength,
/// non-finite vectors), which fromMessage() already rejects.
[[nodiscard]] std::vector<planning::BehaviorHypothesis> toHypotheses(const ObstaclePrediction& sample);

}  // namespace mrnav::dds
