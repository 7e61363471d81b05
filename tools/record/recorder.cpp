#include "record/recorder.hpp"

#include "dds/reader.hpp"
#include "dds/topics.hpp"
#include "record/sample_json.hpp"
#include "service_kit/trace.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <iomanip>
#include <locale>
#include <stdexcept>

namespace mrnav::record {
namespace {

using nlohmann::json;

template <class Msg>
class Tap final : public TopicTap {
 public:
  Tap(const dds::Participant& participant, const std::string& topic, const std::string& profile,
      const dds::ValidationContext& validation, std::shared_ptr<dds::Notifier> notifier)
      : reader_(participant, topic, profile, validation, dds::ReaderOptions{16384, std::move(notifier)}) {}

  std::size_t drain(RecordingSink& sink, double recv_wall_s, double& latest_sim_s) override {
    std::size_t n = 0;
    for (const auto& sample : reader_.take()) {
      if constexpr (std::is_same_v<Msg, msgs::Clock>) {
        latest_sim_s = std::max(latest_sim_s, sample.header.stamp_s);
      }
      sink.sample(reader_.topic(), recv_wall_s, latest_sim_s, toJson(sample));
      ++n;
    }
    return n;
  }

  [[nodiscard]] json statistics() const override {
    const dds::ReaderStatistics s = reader_.statistics();
    json reasons = json::object();
    for (std::size_t r = 0; r < dds::kRejectReasonCount; ++r) {
      const auto reason = static_cast<dds::RejectReason>(r);
      if (s.rejections.count(reason) > 0) {
        reasons[dds::toString(reason)] = s.rejections.count(reason);
      }
    }
    return json{{"accepted", s.accepted},
                {"rejected", s.rejections.total()},
                {"rejected_by_reason", reasons},
                {"samples_lost", s.endpoint.samples_lost},
                {"matched", s.endpoint.matched},
                {"incompatible_qos", s.endpoint.incompatible_qos}};
  }

  void observe(service_kit::EndpointMonitor& monitor) const override { monitor.observe(reader_); }

  [[nodiscard]] const std::string& topic() const override { return reader_.topic(); }

 private:
  dds::Reader<Msg> reader_;
};

}  // namespace

Recorder::Recorder(service_kit::ServiceContext& context, std::unique_ptr<RecordingSink> sink,
                   std::string description, double start_sim_s)
    : context_(context),
      sink_(std::move(sink)),
      description_(std::move(description)),
      participant_(context.options.participant_profile, context.participantOptions()),
      notifier_(std::make_shared<dds::Notifier>()),
      latest_sim_s_(start_sim_s) {
  namespace t = dds::topics;
  namespace q = dds::qos;
  const dds::ValidationContext v = context.validation();
  auto add = [&](auto tag, const char* topic, const char* profile) {
    using Msg = typename decltype(tag)::type;
    taps_.push_back(std::make_unique<Tap<Msg>>(participant_, topic, profile, v, notifier_));
  };
  add(std::common_type<msgs::Clock>{}, t::kClock, q::kStateReader);
  add(std::common_type<msgs::Odometry>{}, t::kOdometry, q::kStateReader);
  add(std::common_type<msgs::MotorSpeeds>{}, t::kMotorSpeeds, q::kCommandReader);
  add(std::common_type<msgs::TeammateShapeState>{}, t::kTeammateShapesStates, q::kStateReader);
  add(std::common_type<msgs::DynamicObstacleShapesStates>{}, t::kDynamicObstacles, q::kStateReader);
  add(std::common_type<msgs::StaticObstacles>{}, t::kRealStaticObstacles, q::kMapReader);
  add(std::common_type<msgs::StaticObstacles>{}, t::kPriorStaticObstacles, q::kMapReader);
  add(std::common_type<msgs::BehaviorPredictions>{}, t::kPredictions, q::kStateReader);
  add(std::common_type<msgs::SeparatingHyperplanes>{}, t::kHyperplanes, q::kStateReader);
  add(std::common_type<msgs::PlanningSignal>{}, t::kPlanningSignals, q::kSignalReader);
  add(std::common_type<msgs::Trajectory>{}, t::kDesiredTrajectory, q::kTrajectoryReader);
  add(std::common_type<msgs::Trajectory>{}, t::kReferenceTrajectory, q::kTrajectoryReader);
  add(std::common_type<msgs::Trajectory>{}, t::kActiveTrajectory, q::kTrajectoryReader);
  add(std::common_type<msgs::CollisionEvent>{}, t::kCollisions, q::kEventReader);
  add(std::common_type<msgs::GoalReachedEvent>{}, t::kGoals, q::kEventReader);
  add(std::common_type<msgs::LifecycleEvent>{}, t::kLifecycle, q::kEventReader);
  spdlog::info("entities created: participant '{}' on domain {}{}, {} readers; recording to {}",
               participant_.profile(), participant_.domainId(), participant_.impaired() ? " (impaired link)" : "",
               taps_.size(), description_);
}

Recorder::~Recorder() = default;

std::size_t Recorder::drainAll() {
  const double wall = service_kit::wallNow();
  std::size_t n = 0;
  for (const auto& tap : taps_) {
    n += tap->drain(*sink_, wall, latest_sim_s_);
  }
  lines_ += n;
  return n;
}

int Recorder::run() {
  spdlog::info("recording until SIGINT/SIGTERM");
  auto last_flush = std::chrono::steady_clock::now();
  while (!context_.shutdown.requested()) {
    notifier_->waitFor(std::chrono::milliseconds(100));
    drainAll();
    for (const auto& tap : taps_) {
      tap->observe(monitor_);
    }
    if (std::chrono::steady_clock::now() - last_flush > std::chrono::seconds(1)) {
      sink_->flush();
      last_flush = std::chrono::steady_clock::now();
    }
  }
  drainAll();
  json statistics = json::object();
  for (const auto& tap : taps_) {
    statistics[tap->topic()] = tap->statistics();
  }
  sink_->finish(service_kit::wallNow(), statistics);
  spdlog::info("recorded {} samples to {}", lines_, description_);
  return service_kit::kExitOk;
}

}  // namespace mrnav::record
