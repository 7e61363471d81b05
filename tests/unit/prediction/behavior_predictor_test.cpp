#include "prediction/behavior_predictor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "prediction/behavior_models.hpp"
#include "prediction/predictor_fits.hpp"

namespace mrnav::prediction {
namespace {

constexpr double kDt = 0.1;  // sensing period of the synthetic histories [s]

struct Noise {
  double position{0.0};  // standard deviation [m]
  double velocity{0.0};  // standard deviation [m/s]
  unsigned seed{1};
};

// An obstacle executing `movement` and the repulsive interaction with one robot flying a straight
// line, sensed every kDt (exactly, or with Gaussian noise as in Sec. 6.4.1.1).
std::vector<Observation> simulate(const planning::MovementModel& movement, double repulsion, Vector3 obstacle,
                                  Vector3 robot, const Vector3& robot_velocity, int samples, Noise noise = {}) {
  const RepulsiveInteraction interaction(repulsion);
  std::mt19937 rng(noise.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const auto jitter = [&](double sigma) { return Vector3(sigma * unit(rng), sigma * unit(rng), sigma * unit(rng)); };
  std::vector<Observation> out;
  for (int k = 0; k < samples; ++k) {
    const Vector3 v = interaction.velocity(obstacle, movement.desiredVelocity(obstacle), robot, robot_velocity);
    Observation o;
    o.t = k * kDt;
    o.obstacle_position = obstacle + jitter(noise.position);
    o.obstacle_velocity = v + jitter(noise.velocity);
    o.robot_position = robot;
    o.robot_velocity = robot_velocity;
    out.push_back(o);
    obstacle += v * kDt;
    robot += robot_velocity * kDt;
  }
  return out;
}

Prediction predictFrom(const std::vector<Observation>& history, PredictorConfig config = {}) {
  config.history_length = static_cast<int>(history.size());
  BehaviorPredictor predictor(config);
  for (const Observation& o : history) {
    EXPECT_TRUE(predictor.observe(7, o));
  }
  return predictor.predict(7);
}

std::size_t mostLikely(const Prediction& p) {
  std::size_t best = 0;
  for (std::size_t j = 1; j < p.behaviors.size(); ++j) {
    if (p.behaviors[j].probability > p.behaviors[best].probability) {
      best = j;
    }
  }
  return best;
}

void expectWellFormed(const Prediction& p) {
  ASSERT_EQ(p.behaviors.size(), 3U);
  ASSERT_EQ(p.errors.size(), 3U);
  double sum = 0.0;
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_TRUE(std::isfinite(p.errors[j]));
    EXPECT_GE(p.errors[j], 0.0);
    EXPECT_TRUE(std::isfinite(p.behaviors[j].probability));
    ASSERT_NE(p.behaviors[j].movement, nullptr);
    ASSERT_NE(p.behaviors[j].interaction, nullptr);
    EXPECT_TRUE(p.behaviors[j].movement->desiredVelocity(Vector3(1, 2, 3)).allFinite());
    sum += p.behaviors[j].probability;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

// Histories the three models produce with a robot passing 1.5-3 m from the obstacle.
std::vector<Observation> goalHistory(Noise noise = {}, double repulsion = 0.4) {
  const GoalAttractiveMovement m(Vector3(8, 6, 3), 1.0);
  return simulate(m, repulsion, Vector3(0, 0, 2), Vector3(2, -2, 2), Vector3(0, 1.5, 0), 20, noise);
}
std::vector<Observation> constantHistory(Noise noise = {}) {
  const ConstantVelocityMovement m(Vector3(0.8, -0.3, 0.1));
  return simulate(m, 0.4, Vector3(0, 0, 2), Vector3(1.5, -2, 2.5), Vector3(0, 1.5, 0), 20, noise);
}
std::vector<Observation> rotatingHistory(Noise noise = {}, double repulsion = 0.4) {
  const RotatingMovement m(Vector3(0.3, -0.2, 1.0), 1.0);
  return simulate(m, repulsion, Vector3(3.3, -0.2, 2), Vector3(5, -3, 2), Vector3(0, 1.5, 0), 20, noise);
}

TEST(PredictorFits, GoalAttractiveWithoutRepulsionFitsTheVelocitiesExactly) {
  // Heading straight for its goal, every ray lies on one line: any goal on it ahead of the last
  // sample explains the history, and the fit keeps the one where the line leaves the goal box.
  const std::vector<Observation> history = goalHistory({}, 0.0);
  const FitInput in = makeFitInput(history);
  const GoalAttractiveFit fit = fitGoalAttractiveRepulsive(in, PredictorConfig{});
  const Vector3 heading = (Vector3(8, 6, 3) - Vector3(0, 0, 2)).normalized();
  const Vector3 ahead = fit.goal - history.back().obstacle_position;
  EXPECT_LT((ahead - ahead.dot(heading) * heading).norm(), 1e-6);
  EXPECT_GT(ahead.dot(heading), 0.0);
  EXPECT_NEAR(fit.speed, 1.0, 1e-6);
  EXPECT_NEAR(fit.repulsion, 0.0, 1e-6);
  const planning::BehaviorHypothesis h{std::make_shared<GoalAttractiveMovement>(fit.goal, fit.speed),
                                       std::make_shared<RepulsiveInteraction>(fit.repulsion), 1.0};
  EXPECT_LT(averageVelocityError(h, in), 1e-6);
}

// An obstacle that reaches its goal within the history and hovers about it (overshooting by at
// most one step).
std::vector<Observation> goalReachedHistory(Noise noise = {}) {
  const GoalAttractiveMovement m(Vector3(1.2, 0.9, 2.2), 1.0);
  return simulate(m, 0.4, Vector3(0, 0, 2), Vector3(-6, -6, 2), Vector3(0, 1.0, 0), 20, noise);
}

TEST(PredictorFits, GoalAttractiveRecoversAGoalReachedWithinTheHistory) {
  const GoalAttractiveFit fit = fitGoalAttractiveRepulsive(makeFitInput(goalReachedHistory()), PredictorConfig{});
  EXPECT_LT((fit.goal - Vector3(1.2, 0.9, 2.2)).norm(), 0.02);
  const GoalAttractiveFit noisy =
      fitGoalAttractiveRepulsive(makeFitInput(goalReachedHistory({0.02, 0.05, 3})), PredictorConfig{});
  EXPECT_LT((noisy.goal - Vector3(1.2, 0.9, 2.2)).norm(), 0.1);
}

TEST(PredictorFits, GoalAttractiveRefinementRemovesTheRepulsionBias) {
  // With the robot pushing, the sensed rays fan out near the bend of the path and the text's
  // two-step goal is biased; re-estimating on v_k - f^ u_k fits the history far better.
  const FitInput in = makeFitInput(goalHistory());
  const auto error = [&](const GoalAttractiveFit& fit) {
    const planning::BehaviorHypothesis h{std::make_shared<GoalAttractiveMovement>(fit.goal, fit.speed),
                                         std::make_shared<RepulsiveInteraction>(fit.repulsion), 1.0};
    return averageVelocityError(h, in);
  };
  PredictorConfig text;
  text.refinement_rounds = 0;
  PredictorConfig refined;
  refined.refinement_rounds = 2;
  const GoalAttractiveFit two_step = fitGoalAttractiveRepulsive(in, text);
  const GoalAttractiveFit fit = fitGoalAttractiveRepulsive(in, refined);
  EXPECT_NEAR(fit.speed, 1.0, 0.05);
  EXPECT_NEAR(fit.repulsion, 0.4, 0.15);
  EXPECT_LT(error(fit), 0.02);
  EXPECT_GT(error(two_step), 5.0 * error(fit));
}

TEST(PredictorFits, HeadingCandidateKeepsNoisyStraightGoalsAhead) {
  // Velocity noise spreads the rays of a straight-moving obstacle; the text's ray fit then puts
  // the goal next to the path. The heading candidate keeps a goal ahead and the error near the
  // noise level (the constant velocity fit's).
  PredictorConfig heading;
  heading.heading_goal_candidate = true;
  int text_worse = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const std::vector<Observation> history = goalHistory({0.02, 0.1, seed}, 0.0);
    const FitInput in = makeFitInput(history);
    const auto error = [&](const GoalAttractiveFit& fit) {
      const planning::BehaviorHypothesis h{std::make_shared<GoalAttractiveMovement>(fit.goal, fit.speed),
                                           std::make_shared<RepulsiveInteraction>(fit.repulsion), 1.0};
      return averageVelocityError(h, in);
    };
    const ConstantVelocityFit cv = fitConstantVelocityRepulsive(in, heading);
    const planning::BehaviorHypothesis cv_h{std::make_shared<ConstantVelocityMovement>(cv.velocity),
                                            std::make_shared<RepulsiveInteraction>(cv.repulsion), 1.0};
    const double text_error = error(fitGoalAttractiveRepulsive(in, PredictorConfig{}));
    const double heading_error = error(fitGoalAttractiveRepulsive(in, heading));
    EXPECT_LE(heading_error, text_error + 1e-12) << "seed " << seed;
    EXPECT_LT(heading_error, 1.2 * averageVelocityError(cv_h, in)) << "seed " << seed;
    text_worse += text_error > 1.2 * averageVelocityError(cv_h, in) ? 1 : 0;
  }
  EXPECT_GE(text_worse, 3);  // the text's estimator alone misses in most seeds
}

TEST(PredictorFits, GoalEstimateStaysInTheGoalBox) {
  PredictorConfig config;
  config.goal_box_min = Vector3(-2, -2, -2);
  config.goal_box_max = Vector3(4, 4, 4);
  const FitInput in = makeFitInput(goalReachedHistory());
  const GoalAttractiveFit fit = fitGoalAttractiveRepulsive(in, config);
  EXPECT_TRUE((fit.goal.array() >= config.goal_box_min.array() - 1e-12).all());
  EXPECT_TRUE((fit.goal.array() <= config.goal_box_max.array() + 1e-12).all());
  config.goal_box_max = Vector3(1.0, 4, 4);
  EXPECT_NEAR(fitGoalAttractiveRepulsive(in, config).goal.x(), 1.0, 1e-12);
}

TEST(PredictorFits, FlatBoxesPinTheirAxis) {
  // A planar workspace: goal and centre boxes of zero height.
  PredictorConfig config;
  config.goal_box_min.z() = config.goal_box_max.z() = 2.2;
  config.rotation_center_box_min.z() = config.rotation_center_box_max.z() = 1.0;
  const GoalAttractiveFit g = fitGoalAttractiveRepulsive(makeFitInput(goalReachedHistory()), config);
  EXPECT_EQ(g.goal.z(), 2.2);
  EXPECT_LT((g.goal.head<2>() - Eigen::Vector2d(1.2, 0.9)).norm(), 0.02);
  const RotatingFit r = fitRotatingRepulsive(makeFitInput(rotatingHistory({}, 0.0)), config);
  EXPECT_EQ(r.center.z(), 1.0);
  EXPECT_LT((r.center.head<2>() - Eigen::Vector2d(0.3, -0.2)).norm(), 1e-4);
}

TEST(PredictorFits, ConstantVelocityRecoversVelocityAndRepulsionExactly) {
  const FitInput in = makeFitInput(constantHistory());
  const ConstantVelocityFit fit = fitConstantVelocityRepulsive(in, PredictorConfig{});
  EXPECT_LT((fit.velocity - Vector3(0.8, -0.3, 0.1)).norm(), 1e-9);
  EXPECT_NEAR(fit.repulsion, 0.4, 1e-9);
}

TEST(PredictorFits, ConstantVelocityWithNoise) {
  const FitInput in = makeFitInput(constantHistory({0.02, 0.05, 4}));
  const ConstantVelocityFit fit = fitConstantVelocityRepulsive(in, PredictorConfig{});
  EXPECT_LT((fit.velocity - Vector3(0.8, -0.3, 0.1)).norm(), 0.08);
  EXPECT_NEAR(fit.repulsion, 0.4, 0.1);
}

TEST(PredictorFits, RotatingRecoversCentreSpeedAndRepulsion) {
  const FitInput in = makeFitInput(rotatingHistory());
  const RotatingFit fit = fitRotatingRepulsive(in, PredictorConfig{});
  EXPECT_LT((fit.center.head<2>() - Eigen::Vector2d(0.3, -0.2)).norm(), 0.06);
  EXPECT_NEAR(fit.speed, 1.0, 0.05);
}

TEST(PredictorFits, RotatingWithoutRepulsionIsExact) {
  const FitInput in = makeFitInput(rotatingHistory({}, 0.0));
  const RotatingFit fit = fitRotatingRepulsive(in, PredictorConfig{});
  EXPECT_LT((fit.center.head<2>() - Eigen::Vector2d(0.3, -0.2)).norm(), 1e-4);
  EXPECT_NEAR(fit.speed, 1.0, 1e-6);
  EXPECT_NEAR(fit.repulsion, 0.0, 1e-6);
}

TEST(PredictorFits, RotatingWithNoise) {
  const FitInput in = makeFitInput(rotatingHistory({0.02, 0.05, 5}));
  const RotatingFit fit = fitRotatingRepulsive(in, PredictorConfig{});
  EXPECT_LT((fit.center.head<2>() - Eigen::Vector2d(0.3, -0.2)).norm(), 0.7);
  EXPECT_NEAR(fit.speed, 1.0, 0.1);
}

TEST(PredictorFits, RotationCentreMinimisesTheMeanAbsoluteDotProduct) {
  // The smoothed L1 fit against a brute-force grid of the unsmoothed objective (no repulsion
  // refinement, so the fitted centre is the text's LP solution).
  PredictorConfig config;
  config.refinement_rounds = 0;
  const std::vector<Observation> history = rotatingHistory({0.02, 0.1, 8});
  const RotatingFit fit = fitRotatingRepulsive(makeFitInput(history), config);
  const auto objective = [&](const Eigen::Vector2d& c) {
    double sum = 0.0;
    for (const Observation& o : history) {
      sum += std::abs(o.obstacle_velocity.head<2>().dot(o.obstacle_position.head<2>() - c));
    }
    return sum;
  };
  const double fitted = objective(fit.center.head<2>());
  double best = std::numeric_limits<double>::infinity();
  for (int i = -200; i <= 200; ++i) {
    for (int j = -200; j <= 200; ++j) {
      best = std::min(best, objective(Eigen::Vector2d(0.3 + i * 0.01, -0.2 + j * 0.01)));
    }
  }
  EXPECT_LE(fitted, best + 20 * config.rotation_fit_smoothing);
}

TEST(PredictorFits, RotationCentreStaysInItsBox) {
  PredictorConfig config;
  config.rotation_center_box_min = Vector3(1, 1, 0);
  config.rotation_center_box_max = Vector3(2, 2, 1);
  const RotatingFit fit = fitRotatingRepulsive(makeFitInput(rotatingHistory()), config);
  EXPECT_TRUE((fit.center.array() >= config.rotation_center_box_min.array() - 1e-12).all());
  EXPECT_TRUE((fit.center.array() <= config.rotation_center_box_max.array() + 1e-12).all());
}

TEST(PredictorFits, SpeedAndRepulsionStayInTheirRanges) {
  PredictorConfig config;
  config.max_desired_speed = 0.5;
  config.max_repulsion_strength = 0.1;
  const GoalAttractiveFit g = fitGoalAttractiveRepulsive(makeFitInput(goalHistory()), config);
  EXPECT_NEAR(g.speed, 0.5, 1e-12);
  EXPECT_NEAR(g.repulsion, 0.1, 1e-12);
  const ConstantVelocityFit c = fitConstantVelocityRepulsive(makeFitInput(constantHistory()), config);
  EXPECT_NEAR(c.repulsion, 0.1, 1e-12);
  // An obstacle attracted by the robot (f < 0) is fitted with the smallest admissible f.
  std::vector<Observation> attracted;
  {
    const Vector3 v0(0.8, 0, 0);
    Vector3 p(0, 0, 2);
    Vector3 q(1.5, -2, 2.5);
    for (int k = 0; k < 20; ++k) {
      Observation o;
      o.t = k * kDt;
      o.obstacle_position = p;
      o.robot_position = q;
      const Vector3 away = p - q;
      o.obstacle_velocity = v0 - 0.5 * away / std::pow(away.norm(), 3);
      attracted.push_back(o);
      p += o.obstacle_velocity * kDt;
      q += Vector3(0, 1.5, 0) * kDt;
    }
  }
  EXPECT_EQ(fitConstantVelocityRepulsive(makeFitInput(attracted), PredictorConfig{}).repulsion, 0.0);
  // With a negative lower bound (Table 6.4 exp. 19) the same history is fitted exactly, f = -0.5.
  PredictorConfig attraction;
  attraction.min_repulsion_strength = -10.0;
  const ConstantVelocityFit a = fitConstantVelocityRepulsive(makeFitInput(attracted), attraction);
  EXPECT_NEAR(a.repulsion, -0.5, 1e-9);
  EXPECT_LT((a.velocity - Vector3(0.8, 0, 0)).norm(), 1e-9);
  attraction.min_repulsion_strength = -0.2;
  EXPECT_NEAR(fitConstantVelocityRepulsive(makeFitInput(attracted), attraction).repulsion, -0.2, 1e-12);
}

TEST(PredictorFits, RepulsionLowerBoundIsValidated) {
  PredictorConfig config;
  config.min_repulsion_strength = 1.0;  // a positive floor below max_repulsion_strength (10)
  EXPECT_NO_THROW(BehaviorPredictor{config});
  config.min_repulsion_strength = 11.0;
  EXPECT_THROW(BehaviorPredictor{config}, std::exception);
  config.min_repulsion_strength = -std::numeric_limits<double>::infinity();
  EXPECT_THROW(BehaviorPredictor{config}, std::exception);
}

TEST(PredictorFits, BoxedLeastSquaresMatchesBruteForce) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::MatrixXd a(6, 2);
    Eigen::VectorXd r(6);
    for (int i = 0; i < 6; ++i) {
      a(i, 0) = u(rng);
      a(i, 1) = u(rng);
      r(i) = 2.0 * u(rng);
    }
    const auto cost = [&](double x, double y) { return (r - x * a.col(0) - y * a.col(1)).squaredNorm(); };
    const BoxedLeastSquares2 s =
        solveBoxedLeastSquares2(a.col(0).squaredNorm(), a.col(0).dot(a.col(1)), a.col(1).squaredNorm(),
                                a.col(0).dot(r), a.col(1).dot(r), 0.0, 1.0, -0.5, 0.5);
    ASSERT_GE(s.x, 0.0);
    ASSERT_LE(s.x, 1.0);
    ASSERT_GE(s.y, -0.5);
    ASSERT_LE(s.y, 0.5);
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 200; ++i) {
      for (int j = 0; j <= 200; ++j) {
        best = std::min(best, cost(i / 200.0, -0.5 + j / 200.0));
      }
    }
    EXPECT_LE(cost(s.x, s.y), best + 1e-12) << "trial " << trial;
  }
}

TEST(PredictorFits, BoxedLeastSquaresGivesAZeroColumnItsLowerBound) {
  const BoxedLeastSquares2 s = solveBoxedLeastSquares2(0.0, 0.0, 4.0, 0.0, 2.0, 0.0, 3.0, 0.0, 3.0);
  EXPECT_EQ(s.x, 0.0);
  EXPECT_NEAR(s.y, 0.5, 1e-15);
}

TEST(PredictorFits, SoftmaxUsesBaseB) {
  const std::vector<double> p = softmaxProbabilities({0.0, 1.0, 2.0}, 0.1);
  const double z = 1.0 + 0.1 + 0.01;
  EXPECT_NEAR(p[0], 1.0 / z, 1e-15);
  EXPECT_NEAR(p[1], 0.1 / z, 1e-15);
  EXPECT_NEAR(p[2], 0.01 / z, 1e-15);
  const std::vector<double> far = softmaxProbabilities({1e6, 2e6, 1e6}, 0.5);
  EXPECT_NEAR(far[0], 0.5, 1e-15);
  EXPECT_EQ(far[1], 0.0);
  EXPECT_TRUE(softmaxProbabilities({}, 0.1).empty());
}

TEST(BehaviorPredictor, CorrectModelIsMostLikely) {
  const Prediction goal = predictFrom(goalReachedHistory());
  expectWellFormed(goal);
  EXPECT_EQ(mostLikely(goal), 0U);
  const Prediction constant = predictFrom(constantHistory());
  expectWellFormed(constant);
  EXPECT_EQ(mostLikely(constant), 1U);
  const Prediction rotating = predictFrom(rotatingHistory());
  expectWellFormed(rotating);
  EXPECT_EQ(mostLikely(rotating), 2U);
}

TEST(BehaviorPredictor, CorrectModelIsMostLikelyUnderNoise) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Noise noise{0.02, 0.05, seed};
    EXPECT_EQ(mostLikely(predictFrom(constantHistory(noise))), 1U) << "seed " << seed;
    EXPECT_EQ(mostLikely(predictFrom(rotatingHistory(noise))), 2U) << "seed " << seed;
  }
}

TEST(BehaviorPredictor, HypothesesCarryTheFittedParameters) {
  const Prediction p = predictFrom(constantHistory());
  expectWellFormed(p);
  const auto* cv = dynamic_cast<const ConstantVelocityMovement*>(p.behaviors[1].movement.get());
  ASSERT_NE(cv, nullptr);
  EXPECT_LT((cv->velocity() - Vector3(0.8, -0.3, 0.1)).norm(), 1e-9);
  const auto* rep = dynamic_cast<const RepulsiveInteraction*>(p.behaviors[1].interaction.get());
  ASSERT_NE(rep, nullptr);
  EXPECT_NEAR(rep->strength(), 0.4, 1e-9);
  EXPECT_LT(p.errors[1], 1e-9);
  EXPECT_NE(dynamic_cast<const GoalAttractiveMovement*>(p.behaviors[0].movement.get()), nullptr);
  EXPECT_NE(dynamic_cast<const RotatingMovement*>(p.behaviors[2].movement.get()), nullptr);
}

TEST(BehaviorPredictor, ErrorsAreTheAverageVelocityErrors) {
  const std::vector<Observation> history = goalHistory({0.02, 0.05, 9});
  const Prediction p = predictFrom(history);
  expectWellFormed(p);
  const FitInput in = makeFitInput(history);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_DOUBLE_EQ(p.errors[j], averageVelocityError(p.behaviors[j], in));
  }
  const std::vector<double> probabilities = softmaxProbabilities(p.errors, 0.1);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_DOUBLE_EQ(p.behaviors[j].probability, probabilities[j]);
  }
}

TEST(BehaviorPredictor, StationaryObstacleGivesFinitePredictions) {
  const ConstantVelocityMovement still(Vector3::Zero());
  const Prediction p = predictFrom(simulate(still, 0.0, Vector3(1, 1, 1), Vector3(-5, 0, 1), Vector3(0, 1, 0), 20));
  expectWellFormed(p);
  for (double e : p.errors) {
    EXPECT_LT(e, 1e-9);
  }
}

TEST(BehaviorPredictor, TwoSamplesAreEnough) {
  std::vector<Observation> history = goalHistory();
  history.resize(2);
  expectWellFormed(predictFrom(history));
  history.resize(1);
  PredictorConfig config;
  BehaviorPredictor predictor(config);
  ASSERT_TRUE(predictor.observe(1, history[0]));
  const Prediction one = predictor.predict(1);
  EXPECT_TRUE(one.behaviors.empty());
  EXPECT_TRUE(one.errors.empty());
  EXPECT_TRUE(predictor.predict(99).behaviors.empty());
}

TEST(BehaviorPredictor, RobotAtTheObstacleGivesFinitePredictions) {
  for (double offset : {0.0, 1e-12, 1e-7, 1e-3}) {
    std::vector<Observation> history = constantHistory();
    for (Observation& o : history) {
      o.robot_position = o.obstacle_position + Vector3(offset, 0, 0);
    }
    expectWellFormed(predictFrom(history));
  }
}

TEST(BehaviorPredictor, IdenticalSamplesGiveFinitePredictions) {
  std::vector<Observation> history(5);
  for (std::size_t k = 0; k < history.size(); ++k) {
    history[k].t = static_cast<double>(k);
    history[k].obstacle_velocity = Vector3(1, 0, 0);
  }
  expectWellFormed(predictFrom(history));
}

TEST(BehaviorPredictor, ObserveRejectsNonFiniteValuesAndTimeNotAdvancing) {
  BehaviorPredictor predictor;
  Observation o;
  o.t = 1.0;
  ASSERT_TRUE(predictor.observe(3, o));
  Observation bad = o;
  bad.t = 2.0;
  bad.obstacle_velocity.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(predictor.observe(3, bad));
  bad = o;
  bad.t = 2.0;
  bad.robot_position.z() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(predictor.observe(3, bad));
  bad = o;
  bad.t = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(predictor.observe(3, bad));
  EXPECT_FALSE(predictor.observe(3, o));  // same time
  bad = o;
  bad.t = 0.5;
  EXPECT_FALSE(predictor.observe(3, bad));  // backwards
  EXPECT_TRUE(predictor.predict(3).behaviors.empty());  // history still has one observation
  o.t = 1.1;
  EXPECT_TRUE(predictor.observe(3, o));
  EXPECT_EQ(predictor.predict(3).behaviors.size(), 3U);
  EXPECT_EQ(predictor.size(), 1U);
  predictor.forget(3);
  EXPECT_EQ(predictor.size(), 0U);
  EXPECT_TRUE(predictor.predict(3).behaviors.empty());
}

TEST(BehaviorPredictor, KeepsOnlyTheLastKObservations) {
  // A rotating prefix followed by K constant velocity samples: only the latter are fitted.
  PredictorConfig config;
  config.history_length = 20;
  BehaviorPredictor predictor(config);
  std::vector<Observation> prefix = rotatingHistory();
  std::vector<Observation> recent = constantHistory();
  double t = 0.0;
  for (Observation o : prefix) {
    o.t = t += kDt;
    ASSERT_TRUE(predictor.observe(5, o));
  }
  for (Observation o : recent) {
    o.t = t += kDt;
    ASSERT_TRUE(predictor.observe(5, o));
  }
  const Prediction p = predictor.predict(5);
  expectWellFormed(p);
  EXPECT_LT(p.errors[1], 1e-9);
}

TEST(BehaviorPredictor, ObstaclesHaveSeparateHistories) {
  BehaviorPredictor predictor;
  for (const Observation& o : constantHistory()) {
    ASSERT_TRUE(predictor.observe(1, o));
  }
  for (const Observation& o : rotatingHistory()) {
    ASSERT_TRUE(predictor.observe(2, o));
  }
  EXPECT_EQ(predictor.size(), 2U);
  EXPECT_EQ(mostLikely(predictor.predict(1)), 1U);
  EXPECT_EQ(mostLikely(predictor.predict(2)), 2U);
}

TEST(PredictorConfig, ValidateReportsEveryViolationWithItsPath) {
  PredictorConfig config;
  config.history_length = 1;
  config.softmax_base = 1.0;
  config.goal_box_min = Vector3(1, 0, 0);
  config.goal_box_max = Vector3(0, 1, 1);
  config.max_desired_speed = 0.0;
  config.max_repulsion_strength = -1.0;
  config.rotation_fit_smoothing = 0.0;
  config.fit_max_iterations = 0;
  config.min_repulsion_strength = std::nan("");
  core::Violations v;
  config.validate(v, "predictor");
  EXPECT_EQ(v.items().size(), 8U);
  EXPECT_NE(v.items()[0].find("predictor.history_length"), std::string::npos);
  EXPECT_THROW(BehaviorPredictor{config}, core::ConfigError);
  core::Violations ok;
  PredictorConfig{}.validate(ok, "predictor");
  EXPECT_TRUE(ok.empty());
}

}  // namespace
}  // namespace mrnav::prediction
