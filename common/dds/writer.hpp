#pragma once
/// Typed writer: converts domain samples (samples.hpp) to generated messages and publishes them;
/// fills the per-writer header sequence number.

#include <chrono>
#include <string>

#include "dds/endpoint.hpp"
#include "dds/topic_types.hpp"

namespace mrnav::dds {

/// Writer of topic `topic` with data_writer profile `profile`. Identity type; not thread-safe.
template <class Msg>
class Writer {
 public:
  using Sample = typename MessageTraits<Msg>::Sample;

  /// Throws ProfileError or DdsError.
  Writer(const Participant& participant, const std::string& topic, const std::string& profile)
      : core_(participant, topic, profile, &MessageTraits<Msg>::createType) {}

  /// Publishes `sample` (its header.seq is replaced by this writer's counter); false when Fast
  /// DDS refused the sample.
  bool write(Sample sample) {
    if constexpr (MessageTraits<Msg>::kHasHeader) {
      sample.header.seq = next_seq_++;
    }
    const Msg message = toMessage(sample);
    return core_.write(&message);
  }

  /// Publishes a message as it is, unvalidated (fault injection in tests, relays).
  bool writeMessage(const Msg& message) { return core_.write(&message); }

  /// Waits until `count` readers are matched.
  bool waitForMatched(std::int32_t count, std::chrono::nanoseconds timeout) {
    return core_.waitForMatched(count, timeout);
  }
  [[nodiscard]] EndpointStatus status() const { return core_.status(); }
  [[nodiscard]] const std::string& topic() const { return core_.topic(); }

 private:
  WriterCore core_;
  std::uint64_t next_seq_{0};
};

}  // namespace mrnav::dds
