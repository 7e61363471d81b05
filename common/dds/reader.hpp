#pragma once
/// Typed, validating reader: the listener queues raw samples, take() (owner thread) decodes and
/// validates them (conversions.hpp) and counts every rejection by reason.

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "dds/endpoint.hpp"
#include "dds/topic_types.hpp"
#include "dds/validation.hpp"

namespace mrnav::dds {

/// What a reader received and refused.
struct ReaderStatistics {
  std::uint64_t accepted{0};
  RejectionCounters rejections;  ///< includes kQueueOverflow
  EndpointStatus endpoint;
};

/// Reader of topic `topic` with data_reader profile `profile`, yielding validated domain
/// samples (MessageTraits<Msg>::Sample). Identity type; not thread-safe (one owner thread).
template <class Msg>
class Reader {
 public:
  using Sample = typename MessageTraits<Msg>::Sample;

  /// Throws ProfileError or DdsError.
  Reader(const Participant& participant, const std::string& topic, const std::string& profile,
         ValidationContext context = {}, ReaderOptions options = {})
      : core_(participant, topic, profile, &MessageTraits<Msg>::createType, std::move(options)),
        context_(std::move(context)) {}

  /// Every valid sample queued since the last call, oldest first; invalid ones are counted. On
  /// a secure participant a sample from a writer in robot k's partition must be about robot k.
  std::vector<Sample> take() {
    std::vector<Sample> out;
    core_.drain([&](const void* raw, std::optional<RobotId> writer_robot) {
      Decoded<Sample> d = fromMessage(*static_cast<const Msg*>(raw), context_);
      if constexpr (MessageTraits<Msg>::kHasHeader) {
        if (d.ok() && writer_robot && d.value->header.robot_id != *writer_robot) {
          d = Decoded<Sample>::reject(RejectReason::kForeignRobot,
                                      "writer in robot " + std::to_string(writer_robot->value) +
                                          "'s partition sent a sample of robot " +
                                          std::to_string(d.value->header.robot_id.value));
        }
      }
      if (d.ok()) {
        ++accepted_;
        out.push_back(std::move(*d.value));
      } else {
        rejections_.add(d.reason, d.detail);
      }
    });
    return out;
  }

  /// True when samples are queued (waits up to `timeout`).
  bool waitForData(std::chrono::nanoseconds timeout) { return core_.waitForData(timeout); }
  /// Waits until `count` writers are matched.
  bool waitForMatched(std::int32_t count, std::chrono::nanoseconds timeout) {
    return core_.waitForMatched(count, timeout);
  }

  [[nodiscard]] ReaderStatistics statistics() const {
    ReaderStatistics s;
    s.accepted = accepted_;
    s.rejections = rejections_;
    s.endpoint = core_.status();
    s.rejections.by_reason[static_cast<std::size_t>(RejectReason::kQueueOverflow)] =
        s.endpoint.queue_overflow;
    return s;
  }
  [[nodiscard]] const std::string& topic() const { return core_.topic(); }
  [[nodiscard]] const ValidationContext& context() const { return context_; }

 private:
  ReaderCore core_;
  ValidationContext context_;
  std::uint64_t accepted_{0};
  RejectionCounters rejections_;
};

}  // namespace mrnav::dds
