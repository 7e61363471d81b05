#include "behavior_predictor/behavior_predictor_service.hpp"

#include "core/config.hpp"
#include "dds/behavior_conversions.hpp"
#include "dds/topics.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <set>
#include <thread>
#include <utility>

namespace mrnav::behavior_predictor {
namespace {

constexpr auto kWaitSlice = std::chrono::milliseconds(100);

}  // namespace

BehaviorPredictorService::BehaviorPredictorService(service_kit::ServiceContext& context)
    : context_(context),
      robot_(context.robot()),
      config_(context.config.stack.predictor),
      predictor_(config_.fit),
      participant_(context.options.participant_profile, context.participantOptions()),
      lifecycle_(participant_, context.spec.name, robot_),
      clock_(context.makeClock(participant_)),
      odometry_reader_(participant_, dds::topics::kOdometry, dds::qos::kStateReader, context.validation()),
      obstacle_reader_(participant_, dds::topics::kDynamicObstacles, dds::qos::kStateReader, context.validation()),
      prediction_writer_(participant_, dds::topics::kPredictions, dds::qos::kStateWriter, context.trace) {
  spdlog::info("config loaded: predictor {}", core::describeConfig(config_));
  spdlog::info("entities created: participant '{}' on domain {}{}, readers {} {}, writers {} {}",
               participant_.profile(), participant_.domainId(), participant_.impaired() ? " (impaired link)" : "",
               dds::topics::kOdometry, dds::topics::kDynamicObstacles, dds::topics::kPredictions,
               dds::topics::kLifecycle);
  lifecycle_.report(dds::LifecycleState::kConfigured,
                    "sensing period " + std::to_string(config_.sensing_period_s) + " s, history " +
                        std::to_string(config_.fit.history_length) + ", softmax base " +
                        std::to_string(config_.fit.softmax_base));
}

BehaviorPredictorService::~BehaviorPredictorService() = default;

void BehaviorPredictorService::receive() {
  for (dds::OdometrySample& o : odometry_reader_.take()) {
    if (o.header.robot_id == robot_ && (!odometry_ || o.header.stamp_s >= odometry_->header.stamp_s)) {
      odometry_ = std::move(o);
    }
  }
  for (dds::DynamicObstaclesSample& s : obstacle_reader_.take()) {
    pending_.push_back(std::move(s));
  }
  monitor_.observe(odometry_reader_);
  monitor_.observe(obstacle_reader_);
  monitor_.observe(prediction_writer_.writer());
}

void BehaviorPredictorService::step(const dds::DynamicObstaclesSample& obstacles) {
  const double t = obstacles.header.stamp_s;
  if (!(t > last_stamp_)) {
    ++stats_.stale_samples;
    return;
  }
  if (t < last_stamp_ + config_.sensing_period_s - 1e-9) {
    ++stats_.skipped_samples;
    return;
  }
  if (!odometry_ || std::abs(odometry_->header.stamp_s - t) > kOdometryTimeout) {
    ++stats_.without_odometry;
    return;
  }
  last_stamp_ = t;
  ++stats_.obstacle_samples;
  const auto started = std::chrono::steady_clock::now();
  std::set<std::uint32_t> seen;
  dds::BehaviorPredictionsSample out;
  out.header.stamp_s = t;
  out.header.time_source = obstacles.header.time_source;
  out.header.robot_id = robot_;
  out.header.frame_id = dds::frames::kWorld;
  for (const dds::ObstacleShapeState& o : obstacles.obstacles) {
    seen.insert(o.obstacle_id);
    prediction::Observation observation;
    observation.t = t;
    observation.obstacle_position = o.position;
    observation.obstacle_velocity = o.velocity;
    observation.robot_position = odometry_->position;
    observation.robot_velocity = odometry_->velocity;
    if (!predictor_.observe(o.obstacle_id, observation)) {
      ++stats_.rejected_observations;
      if (reject_log_.allow()) {
        spdlog::warn("t = {:.3f} s: observation of obstacle {} refused (non-finite or not after its last one); "
                     "{} similar warnings suppressed",
                     t, o.obstacle_id, reject_log_.heldBack());
      }
    }
    const prediction::Prediction p = predictor_.predict(o.obstacle_id);
    if (!p.behaviors.empty()) {
      out.predictions.push_back(dds::toSample(o.obstacle_id, p));
    }
  }
  // Obstacles no longer sensed lose their history (Sec. 6.4.1.2 histories are per sensed obstacle).
  for (auto it = known_.begin(); it != known_.end();) {
    if (seen.count(*it) == 0) {
      predictor_.forget(*it);
      it = known_.erase(it);
    } else {
      ++it;
    }
  }
  known_.insert(seen.begin(), seen.end());
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - started).count();
  stats_.max_step_us = std::max(stats_.max_step_us, us);
  stats_.sum_step_us += us;
  stats_.predictions += out.predictions.size();
  if (prediction_writer_.write(std::move(out))) {
    ++stats_.publications;
  } else {
    spdlog::warn("t = {:.3f} s: behaviour predictions refused by Fast DDS", t);
  }
}

std::string BehaviorPredictorService::statisticsDetail() const {
  const nlohmann::json j{
      {"obstacle_samples", stats_.obstacle_samples},
      {"stale_samples", stats_.stale_samples},
      {"skipped_samples", stats_.skipped_samples},
      {"samples_without_odometry", stats_.without_odometry},
      {"rejected_observations", stats_.rejected_observations},
      {"publications", stats_.publications},
      {"obstacle_predictions", stats_.predictions},
      {"max_step_us", stats_.max_step_us},
      {"mean_step_us", stats_.obstacle_samples > 0 ? stats_.sum_step_us / double(stats_.obstacle_samples) : 0.0},
      {"rejected_samples", monitor_.rejectedTotal()}};
  return j.dump();
}

int BehaviorPredictorService::run() {
  lifecycle_.report(dds::LifecycleState::kRunning, "predicting on every dynamic obstacle sample");
  bool first = true;
  while (!context_.shutdown.requested()) {
    obstacle_reader_.waitForData(kWaitSlice);
    receive();
    std::sort(pending_.begin(), pending_.end(), [](const auto& a, const auto& b) {
      return a.header.stamp_s < b.header.stamp_s;
    });
    for (const dds::DynamicObstaclesSample& s : pending_) {
      if (first && odometry_) {
        spdlog::info("first obstacle sample at t = {:.3f} s with own odometry", s.header.stamp_s);
        first = false;
      }
      step(s);
    }
    pending_.clear();
  }
  lifecycle_.report(dds::LifecycleState::kStopping, "signal " + std::to_string(context_.shutdown.signalNumber()));
  spdlog::info("prediction: {} obstacle samples, {} publications, {} refused observations, {} without odometry",
               stats_.obstacle_samples, stats_.publications, stats_.rejected_observations, stats_.without_odometry);
  lifecycle_.report(dds::LifecycleState::kStopped, statisticsDetail());
  std::this_thread::sleep_for(participant_.impaired() ? std::chrono::seconds(3) : std::chrono::seconds(1));
  return service_kit::kExitOk;
}

}  // namespace mrnav::behavior_predictor
