#pragma once
/// The behavior_predictor process of one robot (Sec. 6.4.1.2). It takes one dynamic obstacle
/// sample (dynamic_obstacle_shapes_and_states) per `stack.predictor.sensing_period_s`, pairs each
/// obstacle's state with the robot's newest own odometry, appends them to the obstacle's history,
/// fits the three predictors (prediction::BehaviorPredictor, `stack.predictor.fit`) and publishes
/// the hypotheses of every obstacle as one BehaviorPredictions sample stamped with the obstacle
/// sample's stamp (state QoS class). Obstacles missing from a sample are forgotten.

#include "dds/clock.hpp"
#include "dds/participant.hpp"
#include "dds/reader.hpp"
#include "dds/samples.hpp"
#include "prediction/behavior_predictor.hpp"
#include "service_kit/lifecycle.hpp"
#include "service_kit/logging.hpp"
#include "service_kit/monitor.hpp"
#include "service_kit/service_main.hpp"
#include "service_kit/stack_config.hpp"
#include "service_kit/trace.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace mrnav::behavior_predictor {

/// Counters of one process, published in its final lifecycle event.
struct PredictorStatistics {
  std::uint64_t obstacle_samples{0};      ///< obstacle samples processed
  std::uint64_t stale_samples{0};         ///< not newer than the last processed one (ignored)
  std::uint64_t skipped_samples{0};       ///< within the sensing period of the last one (ignored)
  std::uint64_t without_odometry{0};      ///< no own odometry within kOdometryTimeout (ignored)
  std::uint64_t rejected_observations{0}; ///< observations BehaviorPredictor::observe refused
  std::uint64_t publications{0};          ///< BehaviorPredictions published
  std::uint64_t predictions{0};           ///< obstacle predictions published
  double max_step_us{0.0};                ///< slowest fit of all obstacles of one sample [us], wall
  double sum_step_us{0.0};
};

/// Own odometry older than this relative to an obstacle sample is not paired with it [s]: the
/// text's histories are synchronous (Sec. 6.4.1.2).
inline constexpr double kOdometryTimeout = 0.25;

/// The service. Identity type; the constructor creates every DDS entity (throws
/// dds::ProfileError / dds::DdsError; core::ConfigError for a bad `stack.predictor`).
class BehaviorPredictorService {
 public:
  explicit BehaviorPredictorService(service_kit::ServiceContext& context);
  ~BehaviorPredictorService();
  BehaviorPredictorService(const BehaviorPredictorService&) = delete;
  BehaviorPredictorService& operator=(const BehaviorPredictorService&) = delete;

  /// Predicts on every obstacle sample until SIGINT/SIGTERM; returns the exit code.
  [[nodiscard]] int run();

 private:
  void receive();
  void step(const dds::DynamicObstaclesSample& obstacles);
  [[nodiscard]] std::string statisticsDetail() const;

  service_kit::ServiceContext& context_;
  RobotId robot_;
  const service_kit::PredictorStackConfig& config_;
  prediction::BehaviorPredictor predictor_;
  dds::Participant participant_;
  service_kit::Lifecycle lifecycle_;
  std::unique_ptr<dds::Clock> clock_;
  dds::Reader<msgs::Odometry> odometry_reader_;
  dds::Reader<msgs::DynamicObstacleShapesStates> obstacle_reader_;
  service_kit::TracedWriter<msgs::BehaviorPredictions> prediction_writer_;
  service_kit::EndpointMonitor monitor_;
  service_kit::RateLimiter reject_log_;
  std::optional<dds::OdometrySample> odometry_;
  std::vector<dds::DynamicObstaclesSample> pending_;
  std::set<std::uint32_t> known_;  ///< obstacles with a history in predictor_
  double last_stamp_{-1e300};
  PredictorStatistics stats_;
};

}  // namespace mrnav::behavior_predictor
