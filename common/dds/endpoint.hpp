#pragma once
/// Type-erased reader and writer cores under the typed Reader<Msg> / Writer<Msg> (reader.hpp,
/// writer.hpp). Listener callbacks only move samples into a bounded queue and count statuses;
/// the owner thread drains the queue (Fast DDS waitset examples; conventions, "Services").

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "core/types.hpp"
#include "dds/participant.hpp"

namespace eprosima::fastdds::dds {
class TopicDataType;
}  // namespace eprosima::fastdds::dds

namespace mrnav::dds {

/// Wakes one owner thread when any of the readers sharing it has data.
class Notifier {
 public:
  /// Called from listener threads.
  void notify();
  /// Blocks until notify() was called since the previous wait returned, or `timeout` elapsed;
  /// true when notified.
  bool waitFor(std::chrono::nanoseconds timeout);

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t generation_{0};
  std::uint64_t seen_{0};
};

/// Matching and QoS status counters of one reader or writer.
struct EndpointStatus {
  std::int32_t matched{0};            ///< currently matched remote endpoints
  std::uint64_t deadline_missed{0};   ///< offered (writer) or requested (reader) deadlines missed
  std::uint64_t incompatible_qos{0};  ///< remote endpoints rejected for incompatible QoS
  std::uint64_t samples_lost{0};      ///< reader: samples DDS knows it lost
  std::uint64_t samples_rejected{0};  ///< reader: samples refused by resource limits
  std::uint64_t samples{0};           ///< reader: samples queued; writer: successful writes
  std::uint64_t queue_overflow{0};    ///< reader: oldest queued samples dropped (owner too slow)
};

/// Options of a reader that are not QoS.
struct ReaderOptions {
  std::size_t queue_capacity{1024};    ///< raw samples kept for the owner; oldest dropped
  std::shared_ptr<Notifier> notifier;  ///< optional shared wake-up (several readers, one thread)
};

/// A DataReader whose listener queues raw samples. Identity type.
class ReaderCore {
 public:
  /// Throws ProfileError (unknown data_reader profile) or DdsError.
  ReaderCore(const Participant& participant, const std::string& topic,
             const std::string& reader_profile,
             eprosima::fastdds::dds::TopicDataType* (*create_type)(), ReaderOptions options);
  ~ReaderCore();
  ReaderCore(const ReaderCore&) = delete;
  ReaderCore& operator=(const ReaderCore&) = delete;

  /// Hands every queued raw sample (a pointer to the generated type) to `consume`, oldest
  /// first, on the calling thread, with the robot of the writer's partition on a secure
  /// participant (nullopt: default partition, or no security); returns how many.
  std::size_t drain(const std::function<void(const void*, std::optional<RobotId>)>& consume);
  /// True when samples are queued, waiting up to `timeout` for one.
  bool waitForData(std::chrono::nanoseconds timeout);
  /// Waits until at least `count` writers are matched.
  bool waitForMatched(std::int32_t count, std::chrono::nanoseconds timeout);
  [[nodiscard]] EndpointStatus status() const;
  [[nodiscard]] const std::string& topic() const;

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

/// A DataWriter with a status-counting listener (a writer deadline without listener crashes
/// Fast DDS 2.9.1, platform-notes.md). Identity type.
class WriterCore {
 public:
  /// Throws ProfileError (unknown data_writer profile) or DdsError.
  WriterCore(const Participant& participant, const std::string& topic,
             const std::string& writer_profile,
             eprosima::fastdds::dds::TopicDataType* (*create_type)());
  ~WriterCore();
  WriterCore(const WriterCore&) = delete;
  WriterCore& operator=(const WriterCore&) = delete;

  /// Publishes one sample of the generated type; false when Fast DDS refused it (e.g. a
  /// reliable history full past max_blocking_time).
  bool write(const void* message);
  /// Waits until at least `count` readers are matched.
  bool waitForMatched(std::int32_t count, std::chrono::nanoseconds timeout);
  [[nodiscard]] EndpointStatus status() const;
  [[nodiscard]] const std::string& topic() const;

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace mrnav::dds
